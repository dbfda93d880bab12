#!/usr/bin/env python3
"""Samples a running ROS graph for scripts/soak.sh until the launch process ends.

Every --period wall seconds: the sim time (/clock), each node's resident memory (VmRSS of the pid
the node reports through its XML-RPC getPid) and, per topic, the messages received per sim second
since the last sample. Each sample is appended to samples.jsonl as it is taken, so that nothing
sampled is lost whatever ends the run. At --seconds of sim time it ends the launch (SIGINT), as it
does on SIGINT or SIGTERM to itself (an early end, with a report of what it sampled) or when the
master goes away; then it writes soak.csv, soak.png (memory and rates over sim time) and
summary.txt. --report-only rebuilds those from samples.jsonl.
"""
import argparse
import csv
import json
import os
import signal
import time
import xmlrpc.client

import rosgraph
import rospy
from rosgraph_msgs.msg import Clock

TOPICS = ["/velodyne_points", "/imu/data", "/active_slam/depth_image", "/active_slam/local_map",
          "/cmd_vel", "/active_slam/decision", "/map"]
WARM_UP = 0.1  # share of the run left out of the memory comparison


def rss_mb(pid):
    try:
        with open("/proc/%d/status" % pid) as status:
            for line in status:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def node_pids(master):
    pids = {}
    # rosgraph.Master strips the status code: [publishers, subscribers, services], each a list of
    # [name, [node, ...]].
    nodes = set()
    for group in master.getSystemState():
        for _, members in group:
            nodes.update(members)
    for node in sorted(nodes):
        if node.startswith("/soak_sampler"):
            continue
        try:
            uri = master.lookupNode(node)
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/soak_sampler")
            if code == 1:
                pids[node] = pid
        except Exception:  # a node going away between the two calls
            pass
    return pids


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", required=True)
    parser.add_argument("--launch-pid", type=int, required=True)
    parser.add_argument("--period", type=float, default=5.0)
    parser.add_argument("--seconds", type=float, default=0.0,
                        help="sim seconds after which the launch is ended (0: when it ends)")
    parser.add_argument("--report-only", action="store_true")
    args = parser.parse_args()
    samples_path = os.path.join(args.out, "samples.jsonl")
    if args.report_only:
        rows, nodes = read_samples(samples_path)
        write_report(args.out, rows, nodes)
        return

    stop = {"asked": False}

    def on_signal(*_):
        stop["asked"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    master = rosgraph.Master("/soak_sampler")
    while True:  # wait for the master and the clock
        try:
            master.getPid()
            break
        except Exception:
            if not os.path.exists("/proc/%d" % args.launch_pid):
                return
            time.sleep(0.5)
    rospy.init_node("soak_sampler", disable_signals=True)
    sim = {"now": None}
    counts = {topic: 0 for topic in TOPICS}

    def on_clock(msg):
        sim["now"] = msg.clock.to_sec()

    def counter(topic):
        def on_message(_):
            counts[topic] += 1
        return on_message

    rospy.Subscriber("/clock", Clock, on_clock, queue_size=10)
    for topic in TOPICS:
        rospy.Subscriber(topic, rospy.AnyMsg, counter(topic), queue_size=50)

    rows = []
    nodes = []
    last_sim = None
    last_counts = dict(counts)
    samples = open(samples_path, "w")
    ending = None  # wall time the launch was told to end
    while os.path.exists("/proc/%d" % args.launch_pid):
        if ending is None and (stop["asked"] or (args.seconds > 0.0 and sim["now"] is not None
                                                 and sim["now"] >= args.seconds)):
            ending = time.time()
            os.kill(args.launch_pid, signal.SIGINT)
        if ending is not None:
            if time.time() - ending > 30.0:
                os.kill(args.launch_pid, signal.SIGKILL)
            time.sleep(0.5)
            continue
        time.sleep(args.period)
        now = sim["now"]
        if now is None:
            continue
        try:
            pids = node_pids(master)
        except Exception:  # the master went away: the launch is ending
            break
        for node in pids:
            if node not in nodes:
                nodes.append(node)
        row = {"wall_s": time.time(), "sim_s": now}
        for node in nodes:
            row["rss_mb " + node] = rss_mb(pids[node]) if node in pids else float("nan")
        if last_sim is not None and now > last_sim:
            for topic in TOPICS:
                row["hz " + topic] = (counts[topic] - last_counts[topic]) / (now - last_sim)
        last_sim, last_counts = now, dict(counts)
        rows.append(row)
        samples.write(json.dumps(row) + "\n")
        samples.flush()
    samples.close()
    write_report(args.out, rows, nodes)


def read_samples(path):
    rows, nodes = [], []
    with open(path) as handle:
        for line in handle:
            if not line.strip():
                continue
            row = json.loads(line)
            rows.append(row)
            for key in row:
                if key.startswith("rss_mb ") and key[7:] not in nodes:
                    nodes.append(key[7:])
    return rows, nodes


def write_report(out, rows, nodes):
    columns = ["wall_s", "sim_s"] + ["rss_mb " + n for n in nodes] + ["hz " + t for t in TOPICS]
    with open(os.path.join(out, "soak.csv"), "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns, restval="")
        writer.writeheader()
        writer.writerows(rows)
    lines = []
    if len(rows) < 3:
        lines.append("soak: too few samples (%d)" % len(rows))
    else:
        sim_span = rows[-1]["sim_s"] - rows[0]["sim_s"]
        wall_span = rows[-1]["wall_s"] - rows[0]["wall_s"]
        lines.append("sim time %.0f s in %.0f s of wall time (x%.2f)"
                     % (sim_span, wall_span, sim_span / max(wall_span, 1e-9)))
        warm = rows[0]["sim_s"] + WARM_UP * sim_span
        after = [r for r in rows if r["sim_s"] >= warm]
        for node in nodes:
            key = "rss_mb " + node
            values = [r[key] for r in after if key in r and r[key] == r[key]]
            if len(values) < 2:
                continue
            growth = 100.0 * (values[-1] - values[0]) / values[0]
            lines.append("%-28s RSS %7.1f -> %7.1f MB after warm-up (%+.1f %%, max %.1f) %s"
                         % (node, values[0], values[-1], growth, max(values),
                            "flat" if abs(growth) <= 5.0 else "NOT FLAT"))
        for topic in TOPICS:
            key = "hz " + topic
            values = sorted(r[key] for r in after if key in r)
            if not values:
                continue
            median = values[len(values) // 2]
            lines.append("%-28s %6.1f Hz median per sim s (min %.1f, max %.1f)"
                         % (topic, median, values[0], values[-1]))
    with open(os.path.join(out, "summary.txt"), "w") as handle:
        handle.write("\n".join(lines) + "\n")
    plot(out, rows, nodes)


def plot(out, rows, nodes):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (memory, rates) = plt.subplots(2, 1, figsize=(10, 8), sharex=True)
    sim = [r["sim_s"] for r in rows]
    for node in nodes:
        key = "rss_mb " + node
        memory.plot(sim, [r.get(key, float("nan")) for r in rows], label=node)
    memory.set_ylabel("resident memory (MB)")
    memory.legend(fontsize=7)
    memory.grid(True)
    for topic in TOPICS:
        key = "hz " + topic
        rates.plot(sim, [r.get(key, float("nan")) for r in rows], label=topic)
    rates.set_ylabel("messages per sim second")
    rates.set_xlabel("sim time (s)")
    rates.legend(fontsize=7)
    rates.grid(True)
    figure.tight_layout()
    figure.savefig(os.path.join(out, "soak.png"), dpi=100)


if __name__ == "__main__":
    main()
