#!/usr/bin/env python3
"""A straightforward PyTorch DDPG, the reference for imb's training throughput.

Same sizes as imb's DDPG (tools/train/ddpg.hpp): actor 4-64-64-1 (ReLU, tanh
out), critic 5-64-64-1 (state and action concatenated, ReLU), batch 256,
Adam (1e-3 both), gamma 0.995, soft updates tau 0.005, Gaussian exploration
noise. The plant is Gym's cart-pole (sim/cartpole.hpp: force 10 N per unit
action, explicit Euler, 20 ms) in plain Python. One DDPG update per env step,
one thread (torch.set_num_threads(1); --threads 0 keeps PyTorch's default),
the way the paper's DDPG trains.

With --export-onnx OUT it instead trains an actor of the same shape to
balance and writes it with torch.onnx.export, for `imb blob import` (README,
"Bring your own policy"): by imitation of the plant's LQR (DAgger: the
actor's own rollouts, labelled by the teacher), which converges in seconds;
the observation scaling is part of the model (Sub/Mul in front of the Gemms).
  python3 bench/pytorch/ddpg_torch.py --export-onnx tests/data/pytorch_actor.onnx \
      --states-csv tests/data/pytorch_actor_actions.csv

It measures env steps (each with one update) per CPU second of this process
(time.process_time) and per wall second, after a warm-up, and prints one CSV
line per repetition plus the median. Written for bench/results/training-throughput.md:
  /usr/bin/python3 bench/pytorch/ddpg_torch.py --steps 3000 --repetitions 5
"""
import argparse
import math
import random
import statistics
import sys
import time

import numpy as np
import torch
import torch.nn as nn


class CartPole:
    """Gym CartPole-v1 dynamics with a continuous force (sim/cartpole.hpp)."""

    gravity, mass_cart, mass_pole, half_length = 9.8, 1.0, 0.1, 0.5
    force_mag, tau = 10.0, 0.02
    theta_limit, x_limit, max_steps = 12 * 2 * math.pi / 360, 2.4, 2000

    def __init__(self, rng):
        self.rng = rng
        self.reset()

    def reset(self):
        self.s = [self.rng.uniform(-0.05, 0.05) for _ in range(4)]
        self.t = 0
        return list(self.s)

    def step(self, action):
        x, x_dot, th, th_dot = self.s
        force = self.force_mag * max(-1.0, min(1.0, action))
        total = self.mass_cart + self.mass_pole
        pml = self.mass_pole * self.half_length
        c, s = math.cos(th), math.sin(th)
        temp = (force + pml * th_dot * th_dot * s) / total
        th_acc = (self.gravity * s - c * temp) / (self.half_length * (4.0 / 3.0 - self.mass_pole * c * c / total))
        x_acc = temp - pml * th_acc * c / total
        self.s = [x + self.tau * x_dot, x_dot + self.tau * x_acc, th + self.tau * th_dot, th_dot + self.tau * th_acc]
        self.t += 1
        x, _, th, _ = self.s
        terminated = abs(x) > self.x_limit or abs(th) > self.theta_limit
        truncated = self.t >= self.max_steps
        return list(self.s), 1.0, terminated, truncated


def mlp(sizes, out_act):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        layers.append(nn.ReLU() if i < len(sizes) - 2 else out_act)
    return nn.Sequential(*layers)


class Ddpg:
    def __init__(self, batch, gamma=0.995, tau=0.005, lr=1e-3):
        self.actor = mlp([4, 64, 64, 1], nn.Tanh())
        self.critic = mlp([5, 64, 64, 1], nn.Identity())
        self.actor_t = mlp([4, 64, 64, 1], nn.Tanh())
        self.critic_t = mlp([5, 64, 64, 1], nn.Identity())
        self.actor_t.load_state_dict(self.actor.state_dict())
        self.critic_t.load_state_dict(self.critic.state_dict())
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=lr)
        self.critic_opt = torch.optim.Adam(self.critic.parameters(), lr=lr)
        self.gamma, self.tau, self.batch = gamma, tau, batch

    def act(self, obs):
        with torch.no_grad():
            return float(self.actor(torch.as_tensor(obs, dtype=torch.float32).unsqueeze(0))[0, 0])

    def update(self, s, a, r, s2, not_done):
        with torch.no_grad():
            q_next = self.critic_t(torch.cat([s2, self.actor_t(s2)], 1))
            target = r + self.gamma * not_done * q_next
        q = self.critic(torch.cat([s, a], 1))
        critic_loss = ((q - target) ** 2).mean()
        self.critic_opt.zero_grad()
        critic_loss.backward()
        self.critic_opt.step()
        actor_loss = -self.critic(torch.cat([s, self.actor(s)], 1)).mean()
        self.actor_opt.zero_grad()
        actor_loss.backward()
        self.actor_opt.step()
        with torch.no_grad():
            for net, tgt in ((self.actor, self.actor_t), (self.critic, self.critic_t)):
                for p, pt in zip(net.parameters(), tgt.parameters()):
                    pt.mul_(1.0 - self.tau).add_(p, alpha=self.tau)


class Buffer:
    def __init__(self, capacity):
        self.s = np.zeros((capacity, 4), np.float32)
        self.a = np.zeros((capacity, 1), np.float32)
        self.r = np.zeros((capacity, 1), np.float32)
        self.s2 = np.zeros((capacity, 4), np.float32)
        self.nd = np.zeros((capacity, 1), np.float32)
        self.capacity, self.size, self.next = capacity, 0, 0

    def add(self, s, a, r, s2, terminal):
        i = self.next
        self.s[i], self.a[i, 0], self.r[i, 0], self.s2[i], self.nd[i, 0] = s, a, r, s2, 0.0 if terminal else 1.0
        self.next = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, rng, n):
        idx = rng.integers(0, self.size, n)
        return tuple(torch.from_numpy(x[idx]) for x in (self.s, self.a, self.r, self.s2, self.nd))


OBS_SCALE = [1 / 2.4, 1 / 3.0, 1 / 0.2095, 1 / 3.5]  # bench_train's normaliser


def run(agent, env, buf, np_rng, py_rng, steps, sigma=0.1):
    """`steps` env steps, each followed by one update; returns (cpu s, wall s)."""
    obs = env.s
    c0, w0 = time.process_time(), time.perf_counter()
    for _ in range(steps):
        n = [o * k for o, k in zip(obs, OBS_SCALE)]
        a = max(-1.0, min(1.0, agent.act(n) + py_rng.gauss(0.0, sigma)))
        s2, r, term, trunc = env.step(a)
        buf.add(n, a, r, [o * k for o, k in zip(s2, OBS_SCALE)], term)
        obs = env.reset() if term or trunc else s2
        agent.update(*buf.sample(np_rng, agent.batch))
    return time.process_time() - c0, time.perf_counter() - w0


def lqr_gains(env, q=(1.0, 1.0, 10.0, 1.0), r=1.0):
    """K with action = -K s: the discrete Riccati fixed point of the Euler step
    linearised at the upright state (sim/lqr.hpp's teacher, in numpy)."""
    def step(s, a):
        env.s, env.t = list(s), 0
        return np.array(env.step(a)[0])
    h = 1e-6
    a_mat = np.stack([(step(h * e, 0.0) - step(-h * e, 0.0)) / (2 * h) for e in np.eye(4)], 1)
    b = (step(np.zeros(4), h) - step(np.zeros(4), -h)) / (2 * h)
    p = np.diag(q)
    for _ in range(100000):
        k = (b @ p @ a_mat) / (r + b @ p @ b)
        nxt = np.diag(q) + a_mat.T @ p @ (a_mat - np.outer(b, k))
        if np.abs(nxt - p).max() < 1e-11 * (1 + np.abs(nxt).max()):
            return k
        p = 0.5 * (nxt + nxt.T)
    raise RuntimeError("Riccati iteration did not converge")


class ScaledActor(nn.Module):
    """The actor with its observation scaling inside: tanh(mlp((s - 0) * scale))."""

    def __init__(self):
        super().__init__()
        self.register_buffer("scale", torch.tensor(OBS_SCALE, dtype=torch.float32))
        self.net = mlp([4, 64, 64, 1], nn.Tanh())

    def forward(self, s):
        return self.net(s * self.scale)


def export_onnx(o):
    """Imitation (DAgger) of the LQR teacher, then torch.onnx.export."""
    py_rng = random.Random(o.seed)
    env = CartPole(py_rng)
    k = lqr_gains(env)
    teach = lambda s: np.clip(-(np.asarray(s) @ k), -1.0, 1.0)
    actor = ScaledActor()
    opt = torch.optim.Adam(actor.parameters(), lr=1e-3)
    states = [[py_rng.uniform(-b, b) for b in (2.0, 2.0, 0.2, 2.0)] for _ in range(20000)]
    for rnd in range(o.dagger_rounds):
        data = torch.tensor(states, dtype=torch.float32)
        target = torch.tensor(teach(states), dtype=torch.float32).unsqueeze(1)
        for _ in range(o.epochs):
            perm = torch.randperm(len(data))
            for i in range(0, len(data), 256):
                idx = perm[i:i + 256]
                loss = ((actor(data[idx]) - target[idx]) ** 2).mean()
                opt.zero_grad()
                loss.backward()
                opt.step()
        survived = 0
        for _ in range(10):  # the actor's own rollouts, noise-free, add the states it visits
            s, done = env.reset(), False
            while not done:
                with torch.no_grad():
                    a = float(actor(torch.tensor([s], dtype=torch.float32))[0, 0])
                states.append(list(s))
                s, _, term, trunc = env.step(a)
                done = term or trunc
            survived += 0 if term else 1
        print(f"round {rnd + 1}: loss {float(loss):.2e}, {survived}/10 rollouts balanced to the time limit", flush=True)
    actor.eval()
    torch.onnx.export(actor, torch.zeros(1, 4), o.export_onnx, input_names=["state"], output_names=["action"],
                      dynamic_axes={"state": {0: "N"}, "action": {0: "N"}}, opset_version=13)
    if o.states_csv:  # PyTorch's own actions on states of the plant's region, to compare with imb's
        rng = np.random.default_rng(o.seed)
        s = (rng.uniform(-1, 1, (o.states_rows, 4)) * np.array([2.0, 2.0, 0.2, 2.0])).astype(np.float32)
        with torch.no_grad():
            a = actor(torch.from_numpy(s)).numpy()[:, 0]
        with open(o.states_csv, "w") as f:
            f.write("x,x_dot,theta,theta_dot,action\n")
            for row, act in zip(s, a):
                # %.9g: every float32 written so that it reads back bit for bit
                f.write(",".join(f"{float(v):.9g}" for v in row) + f",{float(act):.9g}\n")
    print(f"wrote {o.export_onnx} (torch {torch.__version__})")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=3000, help="measured env steps per repetition")
    ap.add_argument("--warmup", type=int, default=500, help="env steps + updates before measuring")
    ap.add_argument("--fill", type=int, default=10000, help="random-action transitions in the buffer first")
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=1,
                    help="torch.set_num_threads (0: PyTorch's own default, every core)")
    ap.add_argument("--export-onnx", metavar="OUT", help="train a balancing actor (imitation) and export it as ONNX")
    ap.add_argument("--states-csv", metavar="CSV", help="with --export-onnx: states and PyTorch's actions on them")
    ap.add_argument("--states-rows", type=int, default=10000)
    ap.add_argument("--dagger-rounds", type=int, default=6)
    ap.add_argument("--epochs", type=int, default=10)
    o = ap.parse_args()
    if o.threads > 0:
        torch.set_num_threads(o.threads)
    torch.manual_seed(o.seed)
    if o.export_onnx:
        return export_onnx(o)
    py_rng, np_rng = random.Random(o.seed), np.random.default_rng(o.seed)
    env, buf, agent = CartPole(py_rng), Buffer(200000), Ddpg(o.batch)
    obs = env.reset()
    for _ in range(o.fill):  # like bench_train's fill_buffer: uniform random actions
        a = py_rng.uniform(-1, 1)
        s2, r, term, trunc = env.step(a)
        buf.add([x * k for x, k in zip(obs, OBS_SCALE)], a, r, [x * k for x, k in zip(s2, OBS_SCALE)], term)
        obs = env.reset() if term or trunc else s2
    run(agent, env, buf, np_rng, py_rng, o.warmup)
    print(f"# torch {torch.__version__}, threads {torch.get_num_threads()}, batch {o.batch}, "
          f"{o.steps} steps per repetition after {o.warmup} warm-up steps")
    print("repetition,cpu_s,wall_s,steps_per_cpu_s,steps_per_wall_s")
    cpu_rates, wall_rates = [], []
    for k in range(o.repetitions):
        cpu, wall = run(agent, env, buf, np_rng, py_rng, o.steps)
        cpu_rates.append(o.steps / cpu)
        wall_rates.append(o.steps / wall)
        print(f"{k + 1},{cpu:.3f},{wall:.3f},{cpu_rates[-1]:.1f},{wall_rates[-1]:.1f}", flush=True)
    print(f"median,,,{statistics.median(cpu_rates):.1f},{statistics.median(wall_rates):.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
