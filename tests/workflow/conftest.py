def pytest_configure(config):
    # Registered here rather than in pyproject.toml, so `-m slurm` / `-m "not slurm"` work
    # without a "unknown marker" warning.
    config.addinivalue_line(
        "markers",
        "slurm: runs the workflow through a real single-node SLURM cluster on this machine "
        "(root; installs slurm-wlm + munge with apt-get if missing; STABMARGIN_SLURM_TEST=0/1 "
        "to force skip/run)",
    )
