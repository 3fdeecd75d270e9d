"""`python -m voxedit.bench`: the same program as `voxedit bench`."""

from voxedit.bench import main

raise SystemExit(main())
