#pragma once
// Scheduling of the lockstep swarm's processes.
//
// In lockstep nobody waits on wall time, only on each other, so the swarm is
// a throughput job: under SCHED_BATCH a woken thread does not preempt the
// running one. Every sample a process sends wakes a thread elsewhere (the
// world's odometry to 15 controllers, a frame to a vision service), and with
// wakeup preemption about half of those sends switched the sender out on
// the spot; this VM's context switches are what most of the swarm's CPU goes
// to. 7-robot bench run: 102k -> 66k context switches, 15 robots 320k ->
// ~215k. Realtime keeps the normal policy: there the robots' services must
// preempt the drawing at once.

#include <string>

namespace visform::core {

// Puts the calling thread, and the threads it starts afterwards, under
// SCHED_BATCH (no privileges needed). Call before any thread is started.
// VISFORM_SCHED_BATCH=0 leaves the policy alone (for A/B runs). Returns an
// empty string, or why the policy was not changed.
std::string useBatchScheduling();

}  // namespace visform::core
