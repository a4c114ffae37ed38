# Learning parameters from interpretations, as the LFI documentation page does (a model of
# our own: a noisy contact sensor).
from tablog.problog.logic import Term
from tablog.problog.program import PrologString
from tablog.problog.learning import lfi

model = """
t(0.5)::touching.
t(0.5)::sensor_ok.
signal :- touching, sensor_ok.
"""
touching, sensor_ok, signal = Term('touching'), Term('sensor_ok'), Term('signal')
examples = [
    [(touching, True), (sensor_ok, True), (signal, True)],
    [(touching, True), (sensor_ok, False), (signal, False)],
    [(touching, False), (sensor_ok, True), (signal, False)],
    [(touching, True), (sensor_ok, True)],
    [(touching, False), (sensor_ok, True)],
]
score, weights, atoms, iteration, lfi_problem = lfi.run_lfi(PrologString(model), examples)
for a, w in zip(atoms, weights):
    print(a, repr(w))
print(lfi_problem.get_model())
