#!/usr/bin/env python3
"""The longest files and functions under a source folder: `python3 tools/longest-code.py src`.

A function runs from its `fn` line to its closing brace (braces counted outside string and
character literals and line comments); a declaration without a body is not counted. Prints the
three longest files and the five longest functions, with their lengths in lines."""
import os,re,sys
root=sys.argv[1]
fns=[];files=[]
pat=re.compile(r'^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?fn\s+(\w+)')
def strip(l):
    l=re.sub(r'"(\\.|[^"\\])*"','""',l)
    l=re.sub(r"'(\\.|[^'\\])'","''",l)
    return l.split('//')[0]
for d,_,fs in os.walk(root):
    for f in fs:
        if not f.endswith('.rs'): continue
        p=os.path.join(d,f); lines=open(p).read().split('\n')
        files.append((len(lines)-1,p))
        for i,l in enumerate(lines):
            m=pat.match(l)
            if not m: continue
            depth=0; seen=False; j=i
            while j<len(lines):
                s=strip(lines[j])
                for ch in s:
                    if ch=='{': depth+=1; seen=True
                    elif ch=='}': depth-=1
                    elif ch==';' and not seen: break
                else:
                    if seen and depth<=0: break
                    j+=1; continue
                break
            if seen: fns.append((j-i+1,p,m.group(6)))
files.sort(reverse=True); fns.sort(reverse=True)
print("files:",files[:3]); print("fns:",fns[:5])
