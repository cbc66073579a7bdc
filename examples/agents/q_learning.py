#!/usr/bin/env python3
"""A Q-learning agent for qmaze, in Python with only the standard library.

qmaze starts this program and talks to it in JSON Lines: one JSON object a line on our
standard input, and we answer each (but "end") with one JSON object a line on our standard
output. Run it with

    qmaze train --agent "python3 examples/agents/q_learning.py"
    qmaze tui --agent "python3 examples/agents/q_learning.py"
    qmaze grade --agent "python3 examples/agents/q_learning.py" --learner q

Anything printed to standard error is shown by qmaze if the agent fails.
"""
import json
import random
import sys

def choose(row, epsilon, rng):
    """Epsilon-greedy: a random move with chance epsilon, else the best one (ties at random)."""
    if rng.random() < epsilon:
        return rng.randrange(4)
    best = max(row)
    return rng.choice([a for a in range(4) if row[a] == best])

def main():
    q = []            # q[state] = [Q(up), Q(down), Q(left), Q(right)]
    alpha = gamma = epsilon = 0.0
    rng = random.Random()
    for line in sys.stdin:
        msg = json.loads(line)
        kind = msg["type"]
        if kind == "start":
            # once, first: the maze's size, the number of states, the rates and a seed
            q = [[0.0, 0.0, 0.0, 0.0] for _ in range(msg["states"])]
            alpha, gamma, epsilon = msg["alpha"], msg["gamma"], msg["epsilon"]
            rng.seed(msg["seed"])
            answer = "{}"
        elif kind == "act":
            epsilon = msg.get("epsilon", epsilon)
            answer = '{"action": %d}' % choose(q[msg["state"]], epsilon, rng)
        elif kind == "learn":
            # the Q-learning update: Q(s,a) += alpha * (r + gamma * max Q(s') - Q(s,a))
            s, a, r, s2 = msg["state"], msg["action"], msg["reward"], msg["next_state"]
            alpha, gamma = msg.get("alpha", alpha), msg.get("gamma", gamma)
            # at the target (done) there is nothing after: no value to bootstrap from
            future = 0.0 if msg["done"] else max(q[s2])
            q[s][a] += alpha * (r + gamma * future - q[s][a])
            answer = '{"q": [%r, %r, %r, %r]' % tuple(q[s])   # repr: as exact as JSON
            if not msg["done"]:
                # the next move too, from the updated table: qmaze then asks no "act" for it
                answer += ', "action": %d' % choose(q[s2], msg.get("epsilon", epsilon), rng)
            answer += "}"
        elif kind == "values":
            answer = json.dumps({"q": q})    # the whole table, for qmaze's heatmap
        elif kind == "end":
            return
        else:
            answer = "{}"        # a message this agent does not know: answer, and go on
        # one line per answer (each a JSON object), flushed at once: qmaze waits for it
        sys.stdout.write(answer + "\n")
        sys.stdout.flush()

if __name__ == "__main__":
    main()
