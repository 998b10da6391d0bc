"""argparse value types shared by deploy/swarm and deploy/netlab."""
import argparse


def positive(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number")
    if v <= 0:
        raise argparse.ArgumentTypeError(f"'{text}' must be > 0")
    return v
