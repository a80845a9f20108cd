"""What tests share that is not a fixture: recorded digests and their recorders (on sys.path by pytest's
``pythonpath`` setting in pyproject.toml, so no test edits ``sys.path``)."""
