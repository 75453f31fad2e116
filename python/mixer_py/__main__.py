"""`python -m mixer_py` is the `mixer-py` command."""

from .cli import main

raise SystemExit(main())
