"""Write the validated configuration of this run (defaults filled) for the CLI stages."""
import sys
from pathlib import Path

import yaml

log = open(snakemake.log[0], "w")  # noqa: F821 (snakemake object injected by the script directive)
sys.stderr = log
out = Path(snakemake.output[0])  # noqa: F821
tmp = out.with_name(out.name + ".part")
tmp.write_text(yaml.safe_dump(dict(snakemake.params.cfg), sort_keys=False))  # noqa: F821
tmp.replace(out)
