#pragma once
// Scheduling of the lockstep swarm's processes.
//
// In lockstep nobody waits on wall time, only on each other, so the swarm is
// a throughput job, and on a machine of few cores its cost is thread
// hand-offs: every sample a process sends wakes a thread elsewhere.
// VISFORM_SCHED chooses:
//
// - batch (the default; no privileges needed): SCHED_BATCH, so a woken
//   thread does not preempt the running one: with wakeup preemption a
//   sender (the world, sending each robot's odometry) is switched out on the
//   spot by the thread its sample woke, and switched back for the next send.
// - fifo (root or RLIMIT_RTPRIO; else batch): SCHED_FIFO priority 1. The
//   kernel pushes a woken real-time thread at once to a CPU running nothing
//   real-time, where the fair class balances lazily (on a virtual machine
//   that exposes no cache topology the kernel may not search the other CPU
//   on a wake-up): a woken fair thread can queue behind the running one
//   while the other CPU idles. The price: while the swarm runs, every other
//   process of the machine shares the kernel's 5 % reserve (a shell command
//   takes seconds); for benchmarks and unattended runs.
// - normal: the policy is left alone.
//
// fifo is guarded by the kernel. A real-time thread that spins turns into a
// livelock of the whole machine: the swarm never gets going, and everything
// else shares the 5 % reserve for as long as the spin lasts. So fifo also
// sets RLIMIT_RTTIME: a thread that runs
// `realtimeWatchdog()` of CPU time without blocking gets SIGXCPU, whose
// handler moves that thread to SCHED_BATCH (it carries on, no longer able to
// starve anyone), and `realtimeDemotions()` counts it. Lockstep threads block
// on every tick, so only a spin ever reaches the limit. A thread still real
// time 10 s past the limit gets the kernel's SIGKILL: a spinning thread that
// blocks SIGXCPU (a library's worker thread, say) has the signal delivered
// to another thread, which is demoted in its place, and the note then
// points at that one.
//
// Realtime mode keeps the normal policy: there the robots' services must
// preempt the drawing at once, and wall time is what is measured.

#include <chrono>
#include <string>

namespace visform::core {

// Puts the calling thread, and the threads it starts afterwards, under the
// lockstep policy chosen by VISFORM_SCHED: "batch" (the default), "fifo" or
// "normal" (leave the policy alone). Call before any thread is started.
// Returns what was applied: "batch", "fifo", "batch (fifo not permitted:
// ...)" or "normal (...)". Throws core::InputError for any other value, and
// under fifo for a bad VISFORM_RT_WATCHDOG_MS.
std::string useLockstepScheduling();

// CPU time a fifo thread may run without blocking before it is demoted:
// 2 s, or VISFORM_RT_WATCHDOG_MS (tests).
std::chrono::milliseconds realtimeWatchdog();

// Threads of this process demoted from fifo by the watchdog so far.
int realtimeDemotions();

// For the process's log at its end: "" when no thread was demoted, else how
// many and why.
std::string realtimeDemotionNote();

}  // namespace visform::core
