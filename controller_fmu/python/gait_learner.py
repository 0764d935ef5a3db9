"""The learner core of controller_fmu/learner in Python, bit for bit.

A port of gl_rng.c (xoshiro128** seeded from (seed, stream)), gl_learner.c
(the paper's Algorithm 1 and its options), gl_iteration.c (the iteration
clock: reward count, SYNC words, timeouts) and gl_atron_actions.c (the
phase-locked ATRON rotations).  Every operation is the C one on doubles in
the same order, so with the same seed the Python learner draws the same
numbers and plays the same actions as atron_basic (tests/python/
fmu/test_python_fmu.py).  It knows nothing of FMI, like the C core.
"""
from __future__ import annotations

M32 = 0xFFFFFFFF
INT32_MAX = 2**31 - 1
PI = 3.14159265358979323846
TWO_PI = 6.28318530717958647692

PAPER, ASE, RANDOM = 0, 1, 2
HOME_STOP, RIGHT_ROTATE, LEFT_ROTATE = 0, 1, 2
VELOCITY, POSITION = 0, 1
MSG_SYNC = 1
BOUNDARY_NONE, BOUNDARY_REWARD, BOUNDARY_NO_REWARD = 0, 1, 2
LEAD, LAG = 0.125, 0.25


def _mix32(x: int) -> int:
    x ^= x >> 16
    x = (x * 0x7FEB352D) & M32
    x ^= x >> 15
    x = (x * 0x846CA68B) & M32
    return x ^ (x >> 16)


def _rotl(x: int, k: int) -> int:
    return ((x << k) | (x >> (32 - k))) & M32


class Rng:
    """xoshiro128**, seeded as gl_rng_seed."""

    def __init__(self, seed: int, stream: int):
        x = _mix32(_mix32(seed & M32) ^ ((stream + 0x9E3779B9) & M32))
        self.s = []
        for _ in range(4):
            x = (x + 0x9E3779B9) & M32
            self.s.append(_mix32(x))
        if not any(self.s):
            self.s[0] = 1

    def next(self) -> int:
        s = self.s
        result = (_rotl((s[1] * 5) & M32, 7) * 9) & M32
        t = (s[1] << 9) & M32
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = _rotl(s[3], 11)
        return result

    def below(self, n: int) -> int:
        limit = (2**32 - n) % n
        while True:
            x = self.next()
            if x >= limit:
                return x % n

    def unit(self) -> float:
        return float(self.next() >> 8) * (1.0 / 16777216.0)


class Learner:
    """One learning process (gl_learner.c)."""

    def __init__(self, strategy: int, alpha: float, epsilon: float, n_actions: int,
                 seed: int, stream: int):
        self.strategy, self.alpha, self.epsilon, self.n = strategy, alpha, epsilon, n_actions
        self.q = [0.0] * n_actions
        self.visited = [False] * n_actions
        self.n_tried = 0
        self.repeated = 0
        self.rng = Rng(seed, stream)
        order = list(range(n_actions))
        for i in range(n_actions, 1, -1):
            j = self.rng.below(i)
            order[i - 1], order[j] = order[j], order[i - 1]
        self.init_order = order
        self.action = order[0] if self._uses_init() else self.rng.below(n_actions)

    def _uses_init(self) -> bool:
        return self.strategy in (PAPER, ASE)

    def max_q(self) -> float:
        best, any_ = 0.0, False
        for a in range(self.n):
            if self.visited[a] and (not any_ or self.q[a] > best):
                best = self.q[a]
            any_ = any_ or self.visited[a]
        return best

    def _greedy(self) -> int:
        best = self.max_q()
        ties = [a for a in range(self.n) if self.visited[a] and self.q[a] == best]
        return ties[0 if len(ties) == 1 else self.rng.below(len(ties))]

    def _epsilon_greedy(self) -> int:
        if self.rng.unit() < self.epsilon:
            return self.rng.below(self.n)
        return self._greedy()

    def reward(self, r: float) -> None:
        a = self.action
        ase_repeat = r > self.q[a] and self.visited[a]
        initialising = self._uses_init() and self.n_tried < self.n
        if self.visited[a]:
            self.q[a] += self.alpha * (r - self.q[a])
        else:
            self.q[a] = r
            self.visited[a] = True
        self.repeated = 0
        if initialising:
            self.n_tried += 1
            if self.n_tried < self.n:
                self.action = self.init_order[self.n_tried]
                return
        if self.strategy == PAPER:
            self.repeated = int(not initialising and self.max_q() < r)
        elif self.strategy == ASE:
            self.repeated = int(not initialising and ase_repeat)
        if self.repeated:
            return
        self.action = self._epsilon_greedy() if self._uses_init() else self.rng.below(self.n)


def sync_word(iteration: int) -> int:
    """The SYNC message word as an FMI Integer (int32)."""
    w = (MSG_SYNC << 24) | (iteration & 0xFFFFFF)
    return w - 2**32 if w >= 2**31 else w


class Clock:
    """The iteration clock (gl_iteration.c): rewards counted from 1."""

    def __init__(self, period: float, timeout: float, start: float):
        self.period, self.timeout = period, timeout
        self.iteration, self.rewards, self.start, self.announce = 0, 0, start, 0

    def _begin(self, iteration: int, start: float) -> None:
        self.iteration, self.start, self.announce = iteration, start, 1

    def _timeouts(self, end: float) -> bool:
        late = end - self.start - self.period * (1 + self.timeout)
        if not late >= 0:
            return False
        beyond = late / self.period
        room = INT32_MAX - self.iteration
        n = room if beyond >= float(room) - 1 else int(beyond) + 1
        if n <= 0:
            return False
        self._begin(self.iteration + n, self.start + float(n) * self.period)
        return True

    def tick(self, now: float, end: float, reward_count: int, msg_in: list[int]) -> int:
        self.announce = 0
        b = BOUNDARY_NONE
        sync = -1
        for w in msg_in:
            u = w & M32
            if u >> 24 == MSG_SYNC and (u & 0xFFFFFF) > sync:
                sync = u & 0xFFFFFF
        if reward_count > self.rewards:
            self.rewards = reward_count
            if reward_count > self.iteration:
                self._begin(reward_count, now)
                b = BOUNDARY_REWARD
        if b == BOUNDARY_NONE and sync > self.iteration:
            self._begin(sync, now)
            b = BOUNDARY_NO_REWARD
        if self._timeouts(end) and b == BOUNDARY_NONE:
            b = BOUNDARY_NO_REWARD
        return b

    def phase(self, now: float) -> float:
        p = (now - self.start) / self.period
        return 0.0 if p < 0 else (1.0 if p > 1 else p)

    def message(self) -> int:
        return sync_word(self.iteration) if self.announce else 0


def _wrap_pi(a: float) -> float:
    if a > TWO_PI or a < -TWO_PI:
        a -= TWO_PI * float(int(a / TWO_PI))
    while a > PI:
        a -= TWO_PI
    while a <= -PI:
        a += TWO_PI
    return a


def _nearest_turn(a: float) -> float:
    turns = a / TWO_PI
    return float(int(turns + (0.5 if turns >= 0 else -0.5))) * TWO_PI


class Rhythm:
    """ATRON actions phase-locked to the iteration (gl_atron_actions.c)."""

    def __init__(self, angle: float):
        self.last_angle = self.unwrapped = angle
        self.origin = _nearest_turn(angle)
        self.given_up = False

    def begin(self) -> None:
        self.origin = _nearest_turn(self.unwrapped)
        self.given_up = False

    def command(self, action: int, angle: float, phase: float, speed: float) -> tuple[int, float]:
        self.unwrapped += _wrap_pi(angle - self.last_angle)
        self.last_angle = angle
        if action == HOME_STOP:
            return POSITION, 0.0
        direction = 1 if action == LEFT_ROTATE else -1
        progress = float(direction) * (self.unwrapped - self.origin) / TWO_PI
        if progress < phase - LAG:
            self.given_up = True
        if self.given_up or progress >= 1:
            return POSITION, 0.0
        if progress > phase + LEAD:
            return VELOCITY, 0.0
        return VELOCITY, float(direction) * speed
