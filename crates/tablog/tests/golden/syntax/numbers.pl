% differs from ProbLog 2.3: ProbLog 2.3's parser rejects 0'c character codes, 0b/0o literals and digit groups; the values follow SWI-Prolog
n(1, 0x1F).
n(2, .5).
n(3, 1.5e3).
n(4, 0'a).
n(5, -3).
n(6, 1_000).
n(7, 0b101).
n(8, 0o17).
query(n(_,_)).
