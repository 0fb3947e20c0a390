#!/usr/bin/python3
"""The reference side of bench_learner's flat MPO figure: one MPO learner step in
PyTorch at the shapes bench_learner uses for `mpo_flat` (HO2 paper, Table 3 sizes: batch
256 single transitions, 20 action samples, 256-256 policy and critic with layer
norm + tanh on the first layer and elu after it, observation 11, action 3), doing
the work of optimizers/mpo's step:

  target pass   target policy on the 2B states s_t, s_t+1; N samples per state;
                target critic on all 2B*N samples
  critic        TD(0) target r + gamma * mean_j Q_target(s_t+1, a_j); 1/2 squared
                error of the online critic; gradient clip 40; Adam
  E-step        temperature dual g(eta) (paper, Eq. 15) on the samples of s_t,
                weights softmax_j(Q / eta), detached
  M-step        decoupled Gaussian likelihood (online mean with target stddev and
                target mean with online stddev), decoupled KL trust regions with
                their multipliers (Eq. 16); gradient clip 40; Adam; one Adam step
                on the softplus-parameterised duals

Prints `pytorch_mpo_flat_steps_per_s_t<T>` for 1 and 2 intra-op threads (or the
comma-separated counts given as the argument), like bench_learner's `key value`
lines. Needs Debian's python3-torch (run with /usr/bin/python3; it is not a
dependency of the build). compare_pytorch.sh runs it in pairs with bench_learner.
"""
import math
import sys
import time

import torch
import torch.nn as nn
import torch.nn.functional as F

BATCH, OBS, ACT, SAMPLES, HIDDEN = 256, 11, 3, 20, 256
GAMMA, EPS, EPS_MU, EPS_SIGMA = 0.99, 0.1, 5e-4, 5e-5


def torso(inputs):
    return nn.Sequential(nn.Linear(inputs, HIDDEN), nn.LayerNorm(HIDDEN), nn.Tanh(),
                         nn.Linear(HIDDEN, HIDDEN), nn.ELU())


class Policy(nn.Module):
    def __init__(self):
        super().__init__()
        self.torso = torso(OBS)
        self.mean = nn.Linear(HIDDEN, ACT)
        self.scale = nn.Linear(HIDDEN, ACT)

    def forward(self, obs):
        x = self.torso(obs)
        return torch.tanh(self.mean(x)), F.softplus(self.scale(x)) * (0.3 / math.log(2.0)) + 1e-4


class Critic(nn.Module):
    def __init__(self):
        super().__init__()
        # [s, tanh(a), one-hot option (K = 1)] as optimizers/mpo's critic input
        self.torso = torso(OBS + ACT + 1)
        self.out = nn.Linear(HIDDEN, 1)

    def forward(self, obs, action):
        one = torch.ones(obs.shape[:-1] + (1,))
        return self.out(self.torso(torch.cat([obs, torch.tanh(action), one], -1))).squeeze(-1)


def gaussian_log_prob(a, mean, std):
    return (-0.5 * ((a - mean) / std) ** 2 - torch.log(std) - 0.5 * math.log(2 * math.pi)).sum(-1)


class Learner:
    def __init__(self):
        torch.manual_seed(1)
        self.policy, self.target_policy = Policy(), Policy()
        self.critic, self.target_critic = Critic(), Critic()
        self.target_policy.load_state_dict(self.policy.state_dict())
        self.target_critic.load_state_dict(self.critic.state_dict())
        inv_softplus = lambda v: v + math.log(-math.expm1(-v))
        self.duals = nn.Parameter(torch.tensor([inv_softplus(10.0), inv_softplus(10.0), inv_softplus(1000.0)]))
        self.policy_adam = torch.optim.Adam(self.policy.parameters(), lr=3e-4)
        self.critic_adam = torch.optim.Adam(self.critic.parameters(), lr=3e-4)
        self.dual_adam = torch.optim.Adam([self.duals], lr=1e-2)

    def step(self, obs, action, reward, next_obs, discount):
        with torch.no_grad():
            states = torch.cat([obs, next_obs])                       # 2B x OBS
            t_mean, t_std = self.target_policy(states)
            samples = t_mean + t_std * torch.randn(SAMPLES, *t_mean.shape)  # N x 2B x A
            q = self.target_critic(states.expand(SAMPLES, -1, -1), samples)  # N x 2B
            target = reward + GAMMA * discount * q[:, BATCH:].mean(0)

        critic_loss = 0.5 * ((self.critic(obs, action) - target) ** 2).mean()
        self.critic_adam.zero_grad()
        critic_loss.backward()
        nn.utils.clip_grad_norm_(self.critic.parameters(), 40.0)
        self.critic_adam.step()

        duals = F.softplus(self.duals) + 1e-8
        eta, alpha_mu, alpha_sigma = duals[0], duals[1].detach(), duals[2].detach()
        q_now = q[:, :BATCH]                                           # N x B
        eta_loss = eta * EPS + eta * (torch.logsumexp(q_now / eta, 0) - math.log(SAMPLES)).mean()
        weights = torch.softmax(q_now / eta.detach(), 0)

        mean, std = self.policy(obs)
        mean_t, std_t = t_mean[:BATCH], t_std[:BATCH]
        a = samples[:, :BATCH]
        likelihood = (weights * (gaussian_log_prob(a, mean, std_t) + gaussian_log_prob(a, mean_t, std))).sum(0).mean()
        kl_mu = (0.5 * ((mean - mean_t) / std_t) ** 2).sum(-1).mean()
        kl_sigma = (torch.log(std / std_t) + 0.5 * (std_t / std) ** 2 - 0.5).sum(-1).mean()
        policy_loss = -likelihood + alpha_mu * kl_mu + alpha_sigma * kl_sigma
        self.policy_adam.zero_grad()
        policy_loss.backward()
        nn.utils.clip_grad_norm_(self.policy.parameters(), 40.0)
        self.policy_adam.step()

        dual_loss = eta_loss + duals[1] * (EPS_MU - kl_mu.detach()) + duals[2] * (EPS_SIGMA - kl_sigma.detach())
        self.dual_adam.zero_grad()
        dual_loss.backward()
        self.dual_adam.step()


def measure(threads, min_steps=5, min_seconds=3.0):
    torch.set_num_threads(threads)
    learner = Learner()
    g = torch.Generator().manual_seed(3)
    obs, next_obs = torch.randn(BATCH, OBS, generator=g), torch.randn(BATCH, OBS, generator=g)
    action = torch.rand(BATCH, ACT, generator=g) * 2 - 1
    reward, discount = torch.rand(BATCH, generator=g), torch.ones(BATCH)
    for _ in range(2):  # warm-up
        learner.step(obs, action, reward, next_obs, discount)
    # At least 5 steps and 3 seconds, as bench_learner measures.
    steps, seconds, start = 0, 0.0, time.perf_counter()
    while steps < min_steps or seconds < min_seconds:
        learner.step(obs, action, reward, next_obs, discount)
        steps += 1
        seconds = time.perf_counter() - start
    return steps / seconds


if __name__ == "__main__":
    # Optional argument: the thread counts to measure, e.g. "1" or "1,2" (default).
    counts = [int(t) for t in sys.argv[1].split(",")] if len(sys.argv) > 1 else [1, 2]
    print(f"pytorch_version {torch.__version__}")
    for threads in counts:
        print(f"pytorch_mpo_flat_steps_per_s_t{threads} {measure(threads):.1f}")
    sys.stdout.flush()
