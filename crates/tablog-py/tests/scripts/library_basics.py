# Building a program in Python and evaluating it, as the "ProbLog as a Python library"
# documentation does (a model of our own).
from tablog.problog.program import SimpleProgram, PrologString
from tablog.problog.logic import Constant, Var, Term, AnnotatedDisjunction
from tablog.problog import get_evaluatable

day, sunny, cloudy, rainy, picnic, query = (
    Term('day'), Term('sunny'), Term('cloudy'), Term('rainy'), Term('picnic'), Term('query'))
D = Var('D')
p = SimpleProgram()
p += day(Constant('sat'))
p += day(Constant('sun'))
p += AnnotatedDisjunction([sunny(D, p=0.5), cloudy(D, p=0.3), rainy(D, p=0.2)], day(D))
p += (picnic << (day(D) & ~rainy(D) & ~cloudy(D)))
p += query(picnic)
p += query(rainy(Constant('sat')))
result = get_evaluatable().create_from(p).evaluate()
for k, v in sorted(result.items(), key=lambda kv: str(kv[0])):
    print(k, repr(v))

model = """
0.6::lit(kitchen). 0.4::lit(hall).
0.1::fuse_blown.
bright(R) :- lit(R), \\+fuse_blown.
seen(R) :- bright(R).
0.3::seen(R) :- lit(R), fuse_blown.
query(bright(_)).
query(seen(kitchen)).
evidence(seen(hall), true).
"""
program = PrologString(model)
result = get_evaluatable().create_from(program).evaluate()
for k, v in sorted(result.items(), key=lambda kv: str(kv[0])):
    print(k, repr(v))
# Evidence given to evaluate() overrides the program's own evidence atoms.
result = get_evaluatable().create_from(program).evaluate(evidence={Term('seen', Term('hall')): False})
for k, v in sorted(result.items(), key=lambda kv: str(kv[0])):
    print(k, repr(v))
