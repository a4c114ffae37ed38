"""ProbLog's learning on tablog: `lfi.run_lfi`."""
