#!/usr/bin/env python3
"""A scripted agent for qmaze's protocol tests: it logs every line it receives to LOG and
answers as MODE says.

    python3 tests/agents/fake.py MODE LOG

MODE: right (always moves right, its row the number of updates so far), offers (the same, its
next move offered with each learn answer), garbage (a line that is
not JSON to act), nan (NaN in its row), seven (action 7), exits (exits after start, a word on
standard error first), hangs (never answers act), keeps-no-table (answers {} to learn),
detaches (starts a helper in a session of its own holding its standard output, then never
answers act), helper-exits (starts a helper holding its standard output, then exits after
start), helper (starts a helper that writes nothing, then moves right). Each helper's pid is
written to LOG.helper.
"""
import json
import subprocess
import sys
import time

mode, log = sys.argv[1], open(sys.argv[2], "w")
updates, states = 0, 0


def helper(holds_output, own_session):
    """A sleeping helper process, its pid written beside the log."""
    out = sys.stdout if holds_output else subprocess.DEVNULL
    p = subprocess.Popen(["sleep", "600"], stdout=out, start_new_session=own_session)
    with open(sys.argv[2] + ".helper", "w") as f:
        f.write(str(p.pid))


if mode == "helper":
    helper(False, False)
    mode = "right"
for line in sys.stdin:
    log.write(line)
    log.flush()
    msg = json.loads(line)
    kind = msg["type"]
    if kind == "start":
        states = msg["states"]
        if mode == "exits":
            sys.stderr.write("oops: this agent gives up\n")
            sys.stderr.flush()
            sys.exit(3)
        if mode == "helper-exits":
            helper(True, False)
            sys.exit(3)
        answer = "{}"
    elif kind == "act":
        if mode == "detaches":
            helper(True, True)
        if mode in ("hangs", "detaches"):
            time.sleep(60)
        answer = {"garbage": "hello there", "seven": '{"action": 7}'}.get(mode, '{"action": "right"}')
    elif kind == "learn":
        updates += 1
        if mode == "offers":
            # the next move offered with the answer, where the run goes on
            answer = json.dumps({"q": [0, 0, 0, -updates], **({} if msg["done"] else {"action": "right"})})
        elif mode == "nan":
            answer = '{"q": [NaN, 0, 0, 0]}'
        elif mode == "keeps-no-table":
            answer = "{}"
        else:
            answer = json.dumps({"q": [0, 0, 0, -updates]})
    elif kind == "values":
        answer = json.dumps({"q": [[0, 0, 0, -s] for s in range(states)]})
    elif kind == "end":
        break
    else:
        answer = "{}"
    sys.stdout.write(answer + "\n")
    sys.stdout.flush()
