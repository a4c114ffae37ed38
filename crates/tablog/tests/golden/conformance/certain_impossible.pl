1.0::sure.
0.0::never.
1::also_sure.
0::also_never.
maybe :- sure, \+ never.
query(sure). query(never). query(also_sure). query(also_never). query(maybe).
