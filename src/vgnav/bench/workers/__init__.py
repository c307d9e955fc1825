"""Scripts the peers' own Pythons run (:func:`vgnav.bench.peers.run_worker`); never imported by vgnav."""
