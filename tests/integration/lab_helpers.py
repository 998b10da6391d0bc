"""Shared by the namespace-testbed tests (swarm_multihost, swarm_netfaults):
whether they can run here, and the lab of network namespaces they run in."""
import contextlib
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import domain_spread  # noqa: E402
from swarm_helpers import SWARM_PROGRAMS, skip_unless_testbed  # noqa: E402

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SWARM = os.path.join(SRC, "deploy", "swarm")
sys.path.insert(0, os.path.join(SRC, "deploy", "lib"))
from visform_swarm import netlab  # noqa: E402


def ready():
    """(skip_unless_testbed's exit code, None) when the programs are not built or
    no testbed can be made here; else (None, this run's DDS domain), printed."""
    rc = skip_unless_testbed(os.path.join(BIN, "bin"), *SWARM_PROGRAMS)
    if rc is not None:
        return rc, None
    domain = domain_spread.apply()
    print(f"DDS domain {domain}")
    return None, domain


@contextlib.contextmanager
def namespace_lab(prefix, hosts, check):
    """netlab.up(hosts) named <prefix><pid>, owned by this process (a reaper
    removes it if this test is killed); at the end it is taken down and `check`
    records that none of its namespaces is left."""
    name = f"{prefix}{os.getpid() % 100000}"
    lab = netlab.up(hosts, name, owner_pid=os.getpid())
    netlab.spawn_reaper(name)
    try:
        yield lab
    finally:
        netlab.down(name)
    check(not [ns for ns in netlab.existing_namespaces() if ns.startswith(name + "-")],
          f"the test's lab {name} is removed")
