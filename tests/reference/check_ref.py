#!/usr/bin/python3
"""Self-checks of model_ref.py: kinematics against finite differences of positions,
added-mass impulse identity, A -> 0."""
import numpy as np
import model_ref as M

rng = np.random.default_rng(1)
m = M.Tentacle(0.2, 0.5, 1.0, 60)
n, L = m.n, m.L
y = m.y0(); y[:n] = rng.normal(0, 0.5, n); y[n:2*n] = rng.normal(0, 3, n)
t = 0.37
K = m.kin(t, y[:, None])
dy = m.rhs(t, y)

def centres(th):
    e = np.stack([-np.cos(th), np.sin(th)])
    nodes = np.concatenate([np.zeros((2, 1)), np.cumsum(L * e, axis=1)], axis=1)
    return nodes[:, :-1] + 0.5 * L * e

h = 1e-6
# velocity of centres by central differences along theta + h*omega
th, om, al = y[:n], y[n:2*n], dy[n:2*n]
def state(dt):  # second-order Taylor of the angles
    return th + om*dt + 0.5*al*dt**2
vel = (centres(state(h)) - centres(state(-h))) / (2*h)
acc = (centres(state(h)) - 2*centres(th) + centres(state(-h))) / h**2
nrm = np.stack([np.sin(th), np.cos(th)])
U_fd = np.sum(vel * nrm, axis=0)
print("max |U - U_fd|        ", np.max(np.abs(U_fd - K["U"][:, 0])), "scale", np.max(np.abs(U_fd)))
P_fd = np.sum(acc * nrm, axis=0)
print("max |P - P_fd|        ", np.max(np.abs(P_fd - K["P"][:, 0])), "scale", np.max(np.abs(P_fd)))
# dU/dt = P - omega W, from U(t+h) along the trajectory
def Ufun(dt):
    th2 = state(dt); om2 = om + al*dt
    yy = y.copy(); yy[:n] = th2; yy[n:2*n] = om2
    return m.kin(t+dt, yy[:, None])["U"][:, 0], th2
(Up, thp), (Um, thm) = Ufun(h), Ufun(-h)
dU = (Up - Um)/(2*h)
print("max |dU/dt-(P-wW)|    ", np.max(np.abs(dU - (K["P"] - K["om"]*K["W"])[:, 0])))
# forward impulse rate == -sum G
imp = lambda U, th_: np.sum(m.ma * U * np.sin(th_))
print("d(imp)/dt + sum G     ", (imp(Up, thp) - imp(Um, thm))/(2*h) + np.sum(K["G"]))
# A -> 0
r = M.Tentacle(0.2, 0.5, 1.0, 0.0).simulate(rtol=1e-8, atol=1e-10)
print("A=0: thrust, velocity ", r["thrust_mN"], r["velocity_cms"])
# waveform derivatives vs finite differences
w = M.Sawtooth(1.3, 70)
ts = np.linspace(0, 2, 7)
print("omega0 fd err         ", np.max(np.abs((w.theta(ts+h)-w.theta(ts-h))/(2*h) - w.omega(ts))))
print("alpha0 fd err         ", np.max(np.abs((w.omega(ts+h)-w.omega(ts-h))/(2*h) - w.alpha(ts))))
print("theta0 range over period", w.theta(np.linspace(0, 1/1.3, 1001)).min(), w.theta(np.linspace(0, 1/1.3, 1001)).max(), np.radians(70))
