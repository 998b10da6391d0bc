"""The DDS domain of one integration test run.

CMake gives each test its own base domain (VISFORM_DOMAIN, 60-89); the run
adds SPAN * (pid % 3) so that two people running the same test at once on one
machine rarely share a domain. SPAN is the width of the base range, so a
spread domain never lands on another test's (with a step narrower than the
range, ctest -j2 could put two tests in one domain and each would see the
other's swarm). Stays below 170, where unit tests start.
"""
import os

LOW, SPAN = 60, 30  # bases LOW .. LOW + SPAN - 1 (tests/integration/CMakeLists.txt)


def apply():
    base = int(os.environ.get("VISFORM_DOMAIN", str(LOW)))
    if not LOW <= base < LOW + SPAN:
        raise SystemExit(f"domain_spread: VISFORM_DOMAIN {base} outside {LOW}-{LOW + SPAN - 1}")
    domain = base + SPAN * (os.getpid() % 3)
    os.environ["VISFORM_DOMAIN"] = str(domain)  # inherited by every child process
    return domain
