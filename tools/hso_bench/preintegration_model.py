import numpy as np
# A smooth bump of scalar along a ray, a ramp transfer function (extinction per unit length).
sigma, peak, s0 = 3.0, 100.0, 20.0
s = lambda t: peak * np.exp(-t * t / (2 * sigma * sigma))
tau = lambda v: 0.05 * np.clip(v - s0, 0, None) / (peak - s0)
T = np.linspace(-30, 30, 600001); exact = np.trapz(tau(s(T)), T)
def plain(h, off):   # point samples, each standing for one step
    t = np.arange(-30 + off, 30, h); return (tau(s(t)) * h).sum()
def pre(h, off):     # the scalar linear between samples, integrated exactly (fine sub-steps)
    t = np.arange(-30 + off, 30, h); a, b = s(t[:-1]), s(t[1:]); u = np.linspace(0, 1, 2001)
    return sum(np.trapz(tau(ai + (bi - ai) * u), u) * h for ai, bi in zip(a, b))
for h in (1, 2, 4):
    offs = np.linspace(0, h, 16, endpoint=False)
    ep = np.mean([abs(plain(h, o) - exact) for o in offs]) / exact; eq = np.mean([abs(pre(h, o) - exact) for o in offs]) / exact
    print(f"step {h}: relative error of the optical depth: point samples {ep:.2e}, linear-segment pre-integration {eq:.2e}")
