# Table of one hard family: python3 report.py FAMILY [RESULTS_DIR] (default: this folder). Written for issue 12.
import csv,collections,sys,math,statistics
def wilson(k,n,z=1.96):
    if n==0: return (0,0)
    p=k/n; d=1+z*z/n; c=p+z*z/(2*n); h=z*math.sqrt(p*(1-p)/n+z*z/(4*n*n))
    return ((c-h)/d*100,(c+h)/d*100)
def q(v,p):
    v=sorted(v); 
    if not v: return float('nan')
    k=(len(v)-1)*p; f=math.floor(k); c=min(f+1,len(v)-1); return v[f]+(v[c]-v[f])*(k-f)
def fl(x):
    try: return float(x)
    except: return None
names={'':'pf default (attraction auto, gradient+fade+hybrid)','attraction=joint;escape=raise_gains':'pf joint descent alone','attraction=pose':'pf pose descent + hybrid (the former default)','escape=raise_gains;joint_fade_Y=0;repulsion=pseudo_inverse':'pf paper form',
'escape=raise_gains;joint_fade_Y=0;repulsion=gradient':'pf gradient','escape=raise_gains;joint_fade_Y=0;repulsion=gradient_visibility':'pf gradient_visibility',
'escape=switch_repulsion;joint_fade_Y=0;repulsion=pseudo_inverse':'pf paper + switch_repulsion','escape=raise_gains;joint_fade_Y=2;repulsion=gradient':'pf gradient+fade',
'escape=random_walk;joint_fade_Y=2;repulsion=gradient':'pf gradient+fade+random_walk','escape=virtual_goal;joint_fade_Y=2;repulsion=gradient':'pf gradient+fade+virtual_goal',
'preset=paper':'pf paper form'}
fam=sys.argv[1]
rows=list(csv.DictReader(open(f'{sys.argv[2] if len(sys.argv) > 2 else __import__("os").path.dirname(__import__("os").path.abspath(__file__))}/{fam}/runs.csv')))
g=collections.OrderedDict()
def key(o):  # the option's old and new name; the pose-descent rows of arm_workspace named like the others
    o=o.replace('joint_fade_radius','joint_fade_Y')
    return o[len('attraction=pose;'):] if o.startswith('attraction=pose;') else o
for r in rows: g.setdefault((r['planner'],key(r['options'])),[]).append(r)
print(f"### {fam}\n")
print("| configuration | success [Wilson 95 %] | status counts | plan CPU ms median [q25, q75] | planned margin px median (min) | tracked margin px median (min) | max tracking error px median (max) |")
print("|---|---|---|---|---|---|---|")
for (p,o),v in g.items():
    n=len(v); c=collections.Counter(r['status'] for r in v); s=c['success']; lo,hi=wilson(s,n)
    t=[fl(r['plan_cpu_ms']) for r in v if fl(r['plan_cpu_ms']) is not None]
    ok=[r for r in v if r['status']=='success']
    pm=[fl(r['planned_min_margin_px']) for r in ok if fl(r['planned_min_margin_px']) is not None]
    tm=[fl(r['tracked_min_margin_px']) for r in ok if fl(r['tracked_min_margin_px']) is not None]
    te=[fl(r['max_tracking_error_px']) for r in ok if fl(r['max_tracking_error_px']) is not None]
    name=names.get(o,o) if p=='potential_field' else p+(f' ({o})' if o else '')
    st=', '.join(f"{k} {c[k]}" for k in sorted(c,key=lambda k:-c[k]))
    f=lambda L,fn: (f"{statistics.median(L):.1f} ({fn(L):.1f})" if L else '-')
    print(f"| {name} | {100*s/n:.1f} % ({s}/{n}) [{lo:.1f}, {hi:.1f}] | {st} | {q(t,.5):.2f} [{q(t,.25):.2f}, {q(t,.75):.2f}] | {f(pm,min)} | {f(tm,min)} | {f(te,max)} |")
