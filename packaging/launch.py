"""Entry script of the frozen app: the same command line as `voxedit`."""

from voxedit.cli import main

raise SystemExit(main())
