"""The DDS domain of one integration test run.

CMake gives each test its own base domain (VISFORM_DOMAIN, 60-75); the run
adds 16 * (pid % 6) so that two people running the same test at once on one
machine rarely share a domain. Stays below 170, where unit tests start.
"""
import os


def apply():
    base = int(os.environ.get("VISFORM_DOMAIN", "60"))
    domain = base + 16 * (os.getpid() % 6)
    os.environ["VISFORM_DOMAIN"] = str(domain)  # inherited by every child process
    return domain
