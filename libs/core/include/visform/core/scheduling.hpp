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
// - normal: the policy is left alone.
//
// Tried and withdrawn: SCHED_FIFO at priority 1. The kernel pushes a woken
// real-time thread at once to a CPU running nothing real-time, where the
// fair class balances lazily (at 15 robots ~13 % of the CPU time is idle
// under batch, mostly while the other CPU has runnable threads waiting), and
// interleaved bench runs gained a lot (15 robots RTF 0.96 -> 1.11, 7 robots
// 1.87 -> 2.35). But once, at the start of a 15-robot run, two vision
// services each had two threads spinning at 100 % under it: the world never
// started, and the machine's other processes got the kernel's 5 % reserve
// for half an hour (gdb and pkill took minutes). A real-time policy turns
// any spin anywhere (ours, Fast DDS's, glibc's) into a livelock; until that
// spin is found, it is not offered. Everything under fifo also starved the
// user's shell: `swarm status` took 8 s.
//
// Realtime mode keeps the normal policy: there the robots' services must
// preempt the drawing at once, and wall time is what is measured.

#include <string>

namespace visform::core {

// Puts the calling thread, and the threads it starts afterwards, under the
// lockstep policy chosen by VISFORM_SCHED: "batch" (the default) or
// "normal" (leave the policy alone). Call before any thread is started.
// Returns what was applied: "batch" or "normal (...)". Throws
// core::InputError for any other value of VISFORM_SCHED (fifo included).
std::string useLockstepScheduling();

}  // namespace visform::core
