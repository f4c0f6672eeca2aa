#!/usr/bin/env python3
# The error of each accepted inter-session loop of a merge against ground truth (issue 24): for the
# sessions of test_merge_e2e kept with PGFF_MERGE_E2E_DIR=DIR (DIR/sim<k> simulated, DIR/batch/merged the
# merge), the rotation and translation error of every loop's T_a_b in the LiDAR frames (nominal
# extrinsic for the estimate, the manifest's true one for the truth, as tests/merge/alignment_error.h),
# per session pair. A merge cannot align sessions better than its loops measure them.
#   scripts/merge_loop_errors.py DIR [MERGED_DIR]
# No numpy: quaternions by hand.
import json, math, sys
def qmul(a,b):
    x1,y1,z1,w1=a; x2,y2,z2,w2=b
    return (w1*x2+x1*w2+y1*z2-z1*y2, w1*y2-x1*z2+y1*w2+z1*x2, w1*z2+x1*y2-y1*x2+z1*w2, w1*w2-x1*x2-y1*y2-z1*z2)
def qinv(q): return (-q[0],-q[1],-q[2],q[3])
def qrot(q,v):
    p=qmul(qmul(q,(v[0],v[1],v[2],0.0)),qinv(q)); return p[:3]
class T:
    def __init__(s,q,t): s.q=q; s.t=tuple(t)
    def __mul__(s,o): r=qrot(s.q,o.t); return T(qmul(s.q,o.q),(s.t[0]+r[0],s.t[1]+r[1],s.t[2]+r[2]))
    def inv(s): qi=qinv(s.q); r=qrot(qi,s.t); return T(qi,(-r[0],-r[1],-r[2]))
    def angle_deg(s): return 2*math.degrees(math.acos(min(1.0,abs(s.q[3]))))
    def norm(s): return math.sqrt(sum(x*x for x in s.t))
def from_rowmajor(m):
    R=[[m[4*r+c] for c in range(3)] for r in range(3)]; t=[m[3],m[7],m[11]]
    tr=R[0][0]+R[1][1]+R[2][2]
    if tr>0:
        S=math.sqrt(tr+1)*2; w=0.25*S; x=(R[2][1]-R[1][2])/S; y=(R[0][2]-R[2][0])/S; z=(R[1][0]-R[0][1])/S
    else:
        i=max(range(3),key=lambda k:R[k][k])
        if i==0: S=math.sqrt(1+R[0][0]-R[1][1]-R[2][2])*2; w=(R[2][1]-R[1][2])/S; x=0.25*S; y=(R[0][1]+R[1][0])/S; z=(R[0][2]+R[2][0])/S
        elif i==1: S=math.sqrt(1+R[1][1]-R[0][0]-R[2][2])*2; w=(R[0][2]-R[2][0])/S; x=(R[0][1]+R[1][0])/S; y=0.25*S; z=(R[1][2]+R[2][1])/S
        else: S=math.sqrt(1+R[2][2]-R[0][0]-R[1][1])*2; w=(R[1][0]-R[0][1])/S; x=(R[0][2]+R[2][0])/S; y=(R[1][2]+R[2][1])/S; z=0.25*S
    return T((x,y,z,w),t)
def tum(path):
    d={}
    for line in open(path):
        if line.startswith('#') or not line.strip(): continue
        v=[float(x) for x in line.split()]
        d[round(v[0]*1e9/1e6)]=T((v[4],v[5],v[6],v[7]),v[1:4])  # key: ms
    return d
def session_truth(root,k,cache={}):  # (ground truth by ms, (nominal, true) extrinsic) of ROOT/sim<k>
    if (root,k) not in cache:
        s=root+'/sim%d'%k
        man=json.load(open(s+'/manifest.json')); nom=from_rowmajor(man['T_imu_lidar'])
        errors=man.get('platform_errors',{})
        tr=from_rowmajor(errors['T_imu_lidar_true']) if 'T_imu_lidar_true' in errors else nom
        cache[(root,k)]=(tum(s+'/gt_scan_end_tum.txt'),(nom,tr))
    return cache[(root,k)]
if __name__=='__main__':
    root=sys.argv[1]; merged=sys.argv[2] if len(sys.argv)>2 else root+'/batch/merged'
    m=json.load(open(merged+'/merge.json'))
    rows=[]
    for l in m['inter_session_loops']:
        if not l['accepted']: continue
        a,b=l['session_a'],l['session_b']
        ta,tb=round(l['stamp_a_ns']/1e6),round(l['stamp_b_ns']/1e6)
        (gta,exta),(gtb,extb)=session_truth(root,a),session_truth(root,b)
        Ga=gta[ta]*exta[1]; Gb=gtb[tb]*extb[1]
        q=l['T_a_b']['q_xyzw']; Tab=T(tuple(q),l['T_a_b']['t_m'])
        Tl=exta[0].inv()*Tab*extb[0]
        E=(Ga.inv()*Gb).inv()*Tl
        rows.append((a,b,E.angle_deg(),E.norm(),l['fitness'],l['rmse_m']))
    for pair in sorted(set((r[0],r[1]) for r in rows)):
        rs=[r for r in rows if (r[0],r[1])==pair]; ang=sorted(r[2] for r in rs); tr=sorted(r[3] for r in rs)
        print(f"{pair}: {len(rs)} loops, rotation error median {ang[len(ang)//2]:.3f} max {ang[-1]:.3f} deg; translation median {tr[len(tr)//2]*100:.1f} max {tr[-1]*100:.1f} cm")
