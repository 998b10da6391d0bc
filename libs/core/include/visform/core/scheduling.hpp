#pragma once
// Scheduling of the lockstep swarm's processes.
//
// In lockstep nobody waits on wall time, only on each other, so the swarm is
// a throughput job, and on this VM kind its cost is thread hand-offs: every
// sample a process sends wakes a thread elsewhere. VISFORM_SCHED chooses:
//
// - batch (the default; no privileges needed): SCHED_BATCH, so a woken
//   thread does not preempt the running one. With wakeup preemption about
//   half of the world's odometry sends switched it out on the spot (7-robot
//   bench: 102k -> 66k context switches).
// - fifo: SCHED_FIFO at priority 1 (root, or RLIMIT_RTPRIO >= 1; else
//   batch). No wakeup preemption either, and the kernel pushes a woken
//   thread at once to a CPU that runs nothing of real-time priority, where
//   the fair class balances lazily (at 15 robots ~13 % of the CPU time was
//   idle under batch, mostly while the other CPU had runnable threads
//   waiting). 15-robot bench, 5 interleaved runs: RTF 0.96 -> 1.11, context
//   switches -22 %; 7 robots 1.87 -> 2.35 (4 runs). The price: the swarm
//   then takes nearly all of both CPUs, and every other process (a shell,
//   `swarm status`) gets only the kernel's 5 % reserve for the fair class,
//   so starting python3 took ~7 s during a 15-robot run. Hence opt-in, for
//   unattended runs and benchmarks. Tried and slower: the world at a higher
//   priority than the services (0.90 of equal priorities: it then preempts
//   them on every wake-up), and the drawing threads under batch with the
//   services under fifo (0.76: the services preempt the drawing).
// - normal: the policy is left alone.
//
// Realtime mode keeps the normal policy: there the robots' services must
// preempt the drawing at once, and wall time is what is measured.

#include <string>

namespace visform::core {

// Puts the calling thread, and the threads it starts afterwards, under the
// lockstep policy chosen by VISFORM_SCHED: "batch" (the default), "fifo"
// (SCHED_FIFO priority 1, or SCHED_BATCH where that is not permitted) or
// "normal" (leave the policy alone). Call before any thread is started.
// Returns what was applied: "fifo", "batch", "batch (fifo not permitted:
// ...)" or "normal (VISFORM_SCHED=normal)". Throws core::InputError for any
// other value of VISFORM_SCHED.
std::string useLockstepScheduling();

}  // namespace visform::core
