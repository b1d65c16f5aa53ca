#pragma once
// How OpenMP's idle threads wait. libgomp's threads poll for about 300,000
// rounds at each barrier before they sleep. Alone on the machine that costs
// nothing; beside another job it burns the time slice the other job's
// threads need, and each of the step's barriers waits for a descheduled
// thread: a 2-thread silt beside another ran 4-9 times slower
// (docs/performance.md, "A shared machine"). 1,000 rounds keep the speed
// alone and share the machine at the fair 2x.
//
// libgomp reads its settings when it is loaded, before main, so the command
// line sets GOMP_SPINCOUNT and executes itself again, once. A user's own
// GOMP_SPINCOUNT or OMP_WAIT_POLICY is left alone.
namespace silt {

inline constexpr const char* kSpinCount = "1000";

// Returns only if nothing needed doing or the re-execution failed (then
// with libgomp's defaults).
void preferShortSpinning(char** argv);

}  // namespace silt
