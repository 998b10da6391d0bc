// The DDS domain of this test process: 170 + pid % 60, so that two people
// running these tests at once on one machine rarely share a domain (their
// samples would mix). Every test in a process uses it; tests in one process
// run one after the other and destroy their participants.
#pragma once

#include <unistd.h>

namespace visform::dds::test {

inline int domain() { return 170 + static_cast<int>(::getpid() % 60); }

}  // namespace visform::dds::test
