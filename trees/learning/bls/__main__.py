from pegbt.trees.learning.bls.train import main

raise SystemExit(main())
