"""Developer experiment (not part of tablog): exact counting by search with component
caching, run on the ground program that `tablog ground` prints, to measure whether a
top-down counter (the method of sharpSAT and d4) gets past the BDD's wall on the `afford`
family (docs/benchmarks.md, "The afford wall").

The search branches on one choice group at a time; after each branch it simplifies the
residual program (true atoms dropped from bodies, false ones and the bodies they kill
removed, atoms without any possible support false), substitutes every atom whose bodies hold
no choice and no negation (so decided chains and cycles collapse into their entry atoms,
bodies absorbed by smaller ones dropped), keeps what some open target reaches, splits it
into components and caches each under its residual rules and targets.

    tablog ground /tmp/b/afford_8.pl > /tmp/a8.pl
    python3 scripts/experiments/afford_count.py /tmp/a8.pl [freq|min]

prints P(evidence), every query's probability (to compare with `tablog prob`) and the
number of components counted; `freq` branches on the group in most residual bodies, `min`
on the lowest group number (the grounding's order)."""
import sys, re, time
from collections import defaultdict
sys.setrecursionlimit(100000)
def split_top(s):
    out=[];d=0;cur=''
    for ch in s:
        if ch in '([': d+=1
        elif ch in ')]': d-=1
        if ch==',' and d==0: out.append(cur.strip()); cur=''
        else: cur+=ch
    if cur.strip(): out.append(cur.strip())
    return out
groups={}  # g -> list of (i, p)
rules=defaultdict(set)
targets={}; queries=[]
for line in open(sys.argv[1]):
    line=line.strip()
    if not line or line.startswith('%'): continue
    if line.startswith('evidence('):
        inner=line[len('evidence('):-2]; parts=split_top(inner)
        targets[parts[0]] = (len(parts)==1 or parts[1]=='true'); continue
    if line.startswith('query('):
        queries.append(line[6:-2]); continue
    if ':-' in line:
        h,b=line[:-1].split(':-',1); h=h.strip()
        lits=[]
        for l in split_top(b):
            neg=l.startswith('\\+')
            if neg: l=l[2:].strip()
            m=re.match(r'choice\((\d+),(\d+),',l)
            if m: lits.append(('c',int(m.group(1)),int(m.group(2)),not neg))
            else: lits.append(('a',l,not neg))
        rules[h].add(frozenset(lits)); continue
    if '::choice(' in line:
        for part in line[:-1].split('; '):
            p,rest=part.split('::',1)
            m=re.match(r'choice\((\d+),(\d+),',rest)
            groups.setdefault(int(m.group(1)),[]).append((int(m.group(2)),eval(p)))
        continue
    # fact
    rules[line[:-1]].add(frozenset())
cache={}
stats=[0,0]
def lit_val(l, assign, val):
    if l[0]=='c':
        g,i,pos=l[1],l[2],l[3]
        if g not in assign: return None
        return (assign[g]==i)==pos
    v=val.get(l[1]); 
    if v is None: return None
    return v==l[2]
def simplify(R, tg):
    # R: dict head->set(frozenset lits) with only open lits; tg: dict atom->req
    R={h:set(bs) for h,bs in R.items()}
    changed=True
    while True:
        # true atoms: empty body
        val={}
        for h,bs in R.items():
            if frozenset() in bs: val[h]=True
        # possible (optimistic): least fixpoint
        poss=set(); 
        ch=True
        while ch:
            ch=False
            for h,bs in R.items():
                if h in poss: continue
                for b in bs:
                    if all((l[0]=='c') or (l[2] and (l[1] in poss or l[1] not in R)) or ((not l[2]) and val.get(l[1])!=True) for l in b):
                        # note: atom not in R = false; positive lit on atom not in R => not possible
                        ok=all(not(l[0]=='a' and l[2] and l[1] not in R) for l in b)
                        if ok: poss.add(h); ch=True; break
        for h in R:
            if h not in poss: val[h]=False
        if not val: break
        for a,v in val.items():
            if a in tg and tg[a]!=v: return None
        NR={}
        for h,bs in R.items():
            if h in val: continue
            nb=set()
            for b in bs:
                keep=[];dead=False
                for l in b:
                    if l[0]=='a':
                        v=val.get(l[1], None if l[1] in R else False)
                        if v is None: keep.append(l)
                        elif v!=l[2]: dead=True;break
                    else: keep.append(l)
                if not dead: nb.add(frozenset(keep))
            NR[h]=nb
        tg={a:v for a,v in tg.items() if a not in val}
        R=NR
    return R,tg
def eliminate(R,tg):
    # substitute pure atoms (no choice lits in bodies, non-target, only positive uses)
    negused=set(l[1] for bs in R.values() for b in bs for l in b if l[0]=='a' and not l[2])
    while True:
        cand=None
        for h,bs in R.items():
            if h in tg or h in negused: continue
            if all(all(l[0]=='a' and l[2] for l in b) for b in bs):
                cand=h;break
        if cand is None: return R
        hb=R.pop(cand)
        hb=[b - {('a',cand,True)} for b in hb if ('a',cand,True) not in b]
        for h,bs in R.items():
            nb=set()
            for b in bs:
                if ('a',cand,True) in b:
                    rest=b-{('a',cand,True)}
                    for x in hb: nb.add(rest|x)
                else: nb.add(b)
            # drop self loops, absorb supersets
            nb={b for b in nb if ('a',h,True) not in b}
            nb2=set()
            for b in sorted(nb,key=len):
                if not any(o<=b for o in nb2): nb2.add(b)
            R[h]=nb2
def relevant(R,tg):
    seen=set(); st=[a for a in tg if a in R]; 
    while st:
        a=st.pop()
        if a in seen: continue
        seen.add(a)
        for b in R[a]:
            for l in b:
                if l[0]=='a' and l[1] in R and l[1] not in seen: st.append(l[1])
    return {h:R[h] for h in seen}
def components(R,tg):
    parent={}
    def f(x):
        while parent.setdefault(x,x)!=x: x=parent[x]
        return x
    def u(a,b): 
        ra,rb=f(a),f(b)
        if ra!=rb: parent[ra]=rb
    for h,bs in R.items():
        f(('a',h))
        for b in bs:
            for l in b:
                u(('a',h), ('a',l[1]) if l[0]=='a' else ('g',l[1]))
    comps=defaultdict(lambda:({},{}))
    for h,bs in R.items(): comps[f(('a',h))][0][h]=bs
    for a,v in tg.items():
        if a in R: comps[f(('a',a))][1][a]=v
    return list(comps.values())
def assign_group(R,g,i):
    NR={}
    for h,bs in R.items():
        nb=set()
        for b in bs:
            keep=[];dead=False
            for l in b:
                if l[0]=='c' and l[1]==g:
                    if (l[2]==i)!=l[3]: dead=True;break
                else: keep.append(l)
            if not dead: nb.add(frozenset(keep))
        NR[h]=nb
    return NR
ORDER=sys.argv[2] if len(sys.argv)>2 else 'freq'
def count(R,tg):
    key=(frozenset((h,frozenset(bs)) for h,bs in R.items()), frozenset(tg.items()))
    if key in cache: stats[1]+=1; return cache[key]
    stats[0]+=1
    if stats[0]%20000==0: print('decisions',stats[0],'cache',len(cache),'hits',stats[1],file=sys.stderr)
    freq=defaultdict(int)
    for bs in R.values():
        for b in bs:
            for l in b:
                if l[0]=='c': freq[l[1]]+=1
    if ORDER=='freq': g=max(freq,key=lambda g:(freq[g],-g))
    else: g=min(freq)
    used=set(l[2] for bs in R.values() for b in bs for l in b if l[0]=='c' and l[1]==g)
    total=0.0; rest=1.0
    outs=[]
    for i,p in groups[g]:
        if i in used: outs.append((i,p)); rest-=p
    if rest>1e-15: outs.append((-1,rest))
    for i,p in outs:
        r=simplify(assign_group(R,g,i),tg)
        if r is None: continue
        R2,tg2=r
        R2=relevant(eliminate(R2,tg2),tg2)
        pr=p
        for cR,ctg in components(R2,tg2):
            pr*=count(cR,ctg)
            if pr==0: break
        total+=pr
    cache[key]=total
    return total
def prob(tg):
    r=simplify(dict(rules),tg)
    if r is None: return 0.0
    R,tg2=r
    R=relevant(eliminate(R,tg2),tg2)
    p=1.0
    for cR,ctg in components(R,tg2): p*=count(cR,ctg)
    return p
t=time.time()
pe=prob(dict(targets))
print('P(e)',pe,'decisions',stats[0],'cache',len(cache),time.time()-t)
for q in queries:
    tg=dict(targets); tg[q]=True
    print(q, prob(tg)/pe)
print('decisions',stats[0],'cache',len(cache),'hits',stats[1],time.time()-t)
