#!/usr/bin/env python3
"""Opens a tipoff flight-line record with the reference MCAP reader from PyPI and counts it.

No tipoff code: `mcap` reads the file, `mcap_ros2` decodes every message from the ros2msg schema
and CDR payload stored in the file (as Foxglove and `ros2 bag` would). Checks that the file was
closed cleanly (summary and footer present) and that every message decodes; prints one JSON
object: the profile, messages per topic, the summary's own count, and a few decoded fields.

Usage: mcap_check.py FILE [--expect-topic TOPIC=N ...] [--min-topic TOPIC=N ...]
Exit code 0 when the file opens, is complete and matches every expectation.
"""

import argparse
import json
import sys
from collections import Counter

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def pairs(items):
    out = {}
    for item in items or []:
        topic, _, n = item.rpartition("=")
        out[topic] = int(n)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("--expect-topic", action="append", help="TOPIC=N: exactly N messages")
    ap.add_argument("--min-topic", action="append", help="TOPIC=N: at least N messages")
    args = ap.parse_args()

    problems = []
    counts = Counter()
    decoded = 0
    last = {}
    with open(args.file, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        if summary is None:
            problems.append("no summary section: the file was not closed cleanly")
        factory = DecoderFactory()
        decoders = {}
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            counts[channel.topic] += 1
            if schema is None:
                continue  # raw undecodable input, kept as received
            if schema.encoding != "ros2msg" or channel.message_encoding != "cdr":
                problems.append(f"{channel.topic}: schema {schema.encoding}, messages {channel.message_encoding}")
                continue
            dec = decoders.get(schema.id)
            if dec is None:
                dec = decoders[schema.id] = factory.decoder_for(channel.message_encoding, schema)
            m = dec(message.data)
            decoded += 1
            kind = channel.topic.rsplit("/", 1)[-1]
            if kind == "wind":
                last["wind_speed_mps"] = m.speed_mps
            elif kind == "advice":
                last["advice_seq"] = m.seq
                last["advice_go"] = m.go
            elif kind == "motor":
                last["motor"] = m.motor
                last["motor_source"] = m.source
    stats_count = None
    channel_counts = {}
    if summary is not None and summary.statistics is not None:
        stats_count = summary.statistics.message_count
        channel_counts = {
            summary.channels[cid].topic: n
            for cid, n in summary.statistics.channel_message_counts.items()
        }
        if stats_count != sum(counts.values()):
            problems.append(f"summary counts {stats_count} messages, the file holds {sum(counts.values())}")
        for topic, n in counts.items():
            if channel_counts.get(topic) != n:
                problems.append(f"{topic}: summary says {channel_counts.get(topic)}, file holds {n}")
    for topic, n in pairs(args.expect_topic).items():
        if counts.get(topic, 0) != n:
            problems.append(f"{topic}: expected {n} messages, found {counts.get(topic, 0)}")
    for topic, n in pairs(args.min_topic).items():
        if counts.get(topic, 0) < n:
            problems.append(f"{topic}: expected at least {n} messages, found {counts.get(topic, 0)}")
    report = {
        "profile": header.profile,
        "library": header.library,
        "complete": summary is not None,
        "counts": dict(counts),
        "summary_message_count": stats_count,
        "decoded": decoded,
        "last": last,
        "problems": problems,
    }
    print(json.dumps(report, sort_keys=True))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
