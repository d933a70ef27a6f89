"""Write the optimal-control model file of this run: the parameter YAML with the config's overrides."""
import sys
from pathlib import Path

import yaml

from stabmargin.io.tables import write_text_atomic
from stabmargin.fsr.parameters import read_model_config

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (injected by the script directive)
cfg = read_model_config(snakemake.input.model, dict(snakemake.params.overrides))  # noqa: F821
header = (f"# {snakemake.input.model} with the workflow's fsr.overrides "  # noqa: F821
          f"{dict(snakemake.params.overrides)}\n")  # noqa: F821
write_text_atomic(header + yaml.safe_dump(cfg, sort_keys=False), Path(snakemake.output[0]))  # noqa: F821
