#!/usr/bin/env python3
"""One random 6R arm written twice: as a URDF with generic origins (roll-pitch-yaw angles, offsets)
and axes, and as the equivalent modified-DH table (Khalil's frames: z on each joint's axis, x on the
common normal to the next axis, the inertial data moved into those frames, gravity into the base
frame), to measure what the frames cost the generated code (BENCHMARKS.md, stop 44).

    ~/.cache/denavit-bench/venv/bin/python3 benches/scripts/generic_urdf_pair.py SEED OUTDIR

Needs numpy (the CasADi bench's venv has it). Asserts that each DH row reproduces its transform
(1e-9); `denavit eval` of both files at one state gives the same B, C, g and τ.
"""
import math
import sys

import numpy as np
if len(sys.argv) != 3:
    sys.exit(__doc__)
rng = np.random.default_rng(int(sys.argv[1]))
out = sys.argv[2]
n=6
def rpy(r,p,y):
    cr,sr,cp,sp,cy,sy=map(float,(math.cos(r),math.sin(r),math.cos(p),math.sin(p),math.cos(y),math.sin(y)))
    Rx=np.array([[1,0,0],[0,cr,-sr],[0,sr,cr]]);Ry=np.array([[cp,0,sp],[0,1,0],[-sp,0,cp]]);Rz=np.array([[cy,-sy,0],[sy,cy,0],[0,0,1]])
    return Rz@Ry@Rx
joints=[]
for i in range(n):
    xyz=np.round(rng.uniform(-0.3,0.3,3),3); r=np.round(rng.uniform(-1.2,1.2,3),3)
    ax=np.round(rng.uniform(-1,1,3),2); ax/=np.linalg.norm(ax)
    m=round(rng.uniform(0.5,4),2); com=np.round(rng.uniform(-0.1,0.1,3),3)
    I=np.diag(rng.uniform(0.02,0.08,3)); off=rng.uniform(-0.004,0.004,(3,3)); I=I+off+off.T; I=np.round(I,4)
    joints.append(dict(xyz=xyz,rpy=r,axis=ax,m=m,com=com,I=I))
# URDF
u=['<?xml version="1.0"?>','<robot name="gen6">','<link name="l0"/>']
for i,j in enumerate(joints):
    u.append(f'<joint name="j{i+1}" type="revolute"><parent link="l{i}"/><child link="l{i+1}"/><origin xyz="{j["xyz"][0]} {j["xyz"][1]} {j["xyz"][2]}" rpy="{j["rpy"][0]} {j["rpy"][1]} {j["rpy"][2]}"/><axis xyz="{j["axis"][0]:.17g} {j["axis"][1]:.17g} {j["axis"][2]:.17g}"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>')
    I=j['I']
    u.append(f'<link name="l{i+1}"><inertial><origin xyz="{j["com"][0]} {j["com"][1]} {j["com"][2]}"/><mass value="{j["m"]}"/><inertia ixx="{I[0,0]}" ixy="{I[0,1]}" ixz="{I[0,2]}" iyy="{I[1,1]}" iyz="{I[1,2]}" izz="{I[2,2]}"/></inertial></link>')
u.append('</robot>')
open(f'{out}/gen6.urdf', 'w').write('\n'.join(u))
# world poses at q=0: link frames
T=np.eye(4); links=[]
for j in joints:
    O=np.eye(4); O[:3,:3]=rpy(*j['rpy']); O[:3,3]=j['xyz']; T=T@O; links.append(T.copy())
zs=[L[:3,:3]@j['axis'] for L,j in zip(links,joints)]; ps=[L[:3,3] for L in links]
# MDH frames: frame i: z along axis i, x along common normal to axis i+1, origin at foot on axis i
frames=[]
for i in range(n):
    z=zs[i]/np.linalg.norm(zs[i]); o=ps[i]
    if i+1<n:
        z2=zs[i+1]/np.linalg.norm(zs[i+1]); c=np.cross(z,z2)
        if np.linalg.norm(c)<1e-9:
            # parallel: x along the perpendicular from line i to point o2
            d=ps[i+1]-o; d=d-np.dot(d,z)*z; x=d/np.linalg.norm(d) if np.linalg.norm(d)>1e-9 else np.cross(z,[1,0,0]); t=0
        else:
            x=c/np.linalg.norm(c)
            # closest points: solve o + t z and o2 + s z2
            w0=o-ps[i+1]; a=1;b=np.dot(z,z2);cc=1;d_=np.dot(z,w0);e=np.dot(z2,w0)
            t=(b*e-cc*d_)/(a*cc-b*b)
        o=o+t*z
    else:
        x=np.cross(z,[1,0,0]) if abs(z[0])<0.9 else np.cross(z,[0,1,0]); x/=np.linalg.norm(x)
    y=np.cross(z,x); F=np.eye(4); F[:3,:3]=np.column_stack([x,y,z]); F[:3,3]=o; frames.append(F)
base=frames[0].copy()  # frame 0 = frame 1 at q=0
rows=[]; prev=base
for i in range(n):
    F=frames[i]; Rrel=np.linalg.inv(prev)@F  # prev -> F
    R=Rrel[:3,:3]; p=Rrel[:3,3]
    # MDH: Rot_x(al) Trans_x(a) Rot_z(th) Trans_z(d)
    al=math.atan2(-R[1,2],R[2,2]); th=math.atan2(-R[0,1],R[0,0]); a=p[0]
    # d: p = (a, -sin(al) d, cos(al) d)
    d= -p[1]/math.sin(al) if abs(math.sin(al))>0.5 else p[2]/math.cos(al)
    # residual check
    def rx(t):return np.array([[1,0,0],[0,math.cos(t),-math.sin(t)],[0,math.sin(t),math.cos(t)]])
    def rz(t):return np.array([[math.cos(t),-math.sin(t),0],[math.sin(t),math.cos(t),0],[0,0,1]])
    assert np.allclose(rx(al)@rz(th),R,atol=1e-9),(i,R)
    assert np.allclose([a,-math.sin(al)*d,math.cos(al)*d],p,atol=1e-9),(i,p)
    # inertia in MDH frame i: URDF link frame L_i -> F_i
    L=links[i]; M=np.linalg.inv(F)@L; j=joints[i]
    com=M[:3,:3]@j['com']+M[:3,3]; I=M[:3,:3]@j['I']@M[:3,:3].T
    rows.append((al,a,th,d,j['m'],com,I)); prev=F
g=np.linalg.inv(base[:3,:3])@np.array([0,0,-9.81])
t=['name = "gen6_mdh"','convention = "mdh"',f'gravity = [{g[0]:.17g}, {g[1]:.17g}, {g[2]:.17g}]']
for al,a,th,d,m,com,I in rows:
    t+=['','[[joint]]','type = "revolute"',f'alpha = {al:.17g}',f'a = {a:.17g}',f'd = {d:.17g}',f'offset = {th:.17g}',f'mass = {m}',f'com = [{com[0]:.17g}, {com[1]:.17g}, {com[2]:.17g}]',f'inertia = {{ xx = {I[0,0]:.17g}, yy = {I[1,1]:.17g}, zz = {I[2,2]:.17g}, xy = {I[0,1]:.17g}, xz = {I[0,2]:.17g}, yz = {I[1,2]:.17g} }}']
open(f'{out}/gen6_mdh.toml', 'w').write('\n'.join(t)+'\n')
print(f'wrote {out}/gen6.urdf and {out}/gen6_mdh.toml')
