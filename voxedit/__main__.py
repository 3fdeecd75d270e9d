"""`python -m voxedit` runs the same command line as `voxedit`."""

from voxedit.cli import main

raise SystemExit(main())
