#!/usr/bin/env python3
"""Import cycles between the files of `src/`: `python3 tools/import-cycles.py` (from the crate's
root). An edge goes from a file to the module file a `crate::...` or `super::...` path names
(the longest prefix that is a module file; comments and `#[cfg(test)] mod tests` aside, a
file's own submodules not counted); every strongly connected component of more than one file
is printed. A file-level approximation of Rust's name resolution, for reviews."""
import os,re,sys
root='src'
files={}
for d,_,fs in os.walk(root):
    for f in fs:
        if f.endswith('.rs'):
            p=os.path.join(d,f)
            files[p]=open(p).read()
def modpath(p):
    q=p[len(root)+1:-3].split('/')
    if q[-1] in('mod','lib','main'): q=q[:-1]
    return q
bymod={tuple(modpath(p)):p for p in files}
def resolve(parts):
    # longest prefix that is a module file
    for k in range(len(parts),0,-1):
        t=tuple(parts[:k])
        if t in bymod: return bymod[t]
    return None
def expand(tree):
    """`a::{b, c::{d, e}}` as its paths `a::b`, `a::c::d`, `a::c::e`."""
    if '{' not in tree:
        return [tree]
    i = tree.index('{')
    prefix, inner = tree[:i], tree[i + 1:tree.rindex('}')]
    parts, depth, cur = [], 0, ''
    for ch in inner:
        if ch == ',' and depth == 0:
            parts.append(cur); cur = ''
            continue
        depth += (ch == '{') - (ch == '}')
        cur += ch
    parts.append(cur)
    return [q for part in parts if part for q in expand(prefix + part)]

edges={p:set() for p in files}
for p,s in files.items():
    s=re.sub(r'#\[cfg\(test\)\]\s*mod tests\s*\{.*','',s,flags=re.S)
    s=re.sub(r"//[^\n]*","",s)
    me=modpath(p)
    paths = [m.group(0) for m in re.finditer(r'\b(?:crate|super)(?:::\w+)+', s)]
    for u in re.finditer(r'\buse\s+((?:crate|super)::[^;]*);', s, flags=re.S):
        paths.extend(expand(re.sub(r'\s+', '', re.sub(r'\s+as\s+\w+', '', u.group(1)))))
    for path in paths:
        head, *parts = path.split('::')
        parts = [x for x in parts if x and x not in ('self', '*')]
        # `super` from a/b.rs and from a/b/mod.rs both name module a
        full = parts if head == 'crate' else me[:-1] + parts
        t=resolve(full)
        if t and t!=p and not (tuple(modpath(t))==tuple(me[:len(modpath(t))])): edges[p].add(t)
# find cycles (SCCs)
idx={};low={};st=[];on=set();out=[];c=[0]
sys.setrecursionlimit(10000)
def sc(v):
    idx[v]=low[v]=c[0];c[0]+=1;st.append(v);on.add(v)
    for w in edges[v]:
        if w not in idx: sc(w);low[v]=min(low[v],low[w])
        elif w in on: low[v]=min(low[v],idx[w])
    if low[v]==idx[v]:
        comp=[]
        while True:
            w=st.pop();on.discard(w);comp.append(w)
            if w==v:break
        if len(comp)>1: out.append(comp)
for v in files:
    if v not in idx: sc(v)
for comp in out: print(sorted(comp))
print(len(out),"cycles")
