"""ProbLog's tasks on tablog: `dtproblog`, `sample`."""
