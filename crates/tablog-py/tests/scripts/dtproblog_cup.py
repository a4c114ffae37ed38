# Choosing actions with DTProbLog from Python, as its documentation page does (a model of
# our own: a robot deciding how to move a cup).
from tablog.problog.tasks.dtproblog import dtproblog
from tablog.problog.program import PrologString

model = """
?::push.
?::grasp.
0.7::slides :- push.
0.9::lifted :- grasp.
0.2::spills :- push.
0.05::spills :- grasp.
moved :- slides.
moved :- lifted.
utility(moved, 10).
utility(spills, -25).
utility(grasp, -3).
utility(push, -1).
"""
decisions, score, statistics = dtproblog(PrologString(model))
for name, value in sorted(decisions.items(), key=lambda kv: str(kv[0])):
    print('%s: %s' % (name, value))
print(repr(score))
