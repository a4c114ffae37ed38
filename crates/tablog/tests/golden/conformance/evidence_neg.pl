0.4::rain. 0.3::sprinkle.
wet :- rain.
wet :- sprinkle.
slippery :- wet.
evidence(\+ rain).
query(sprinkle).
query(slippery).
query(wet).
