// Parallel loops of the core on TBB's thread pool, the pool Embree builds its BVH on: the
// threads are started once per process, never per call (Documentation/ARCHITECTURE.md,
// "Threads").
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "BuildProgress.h"

namespace sq
{

/// The number of chunks forEachChunk makes of `count` items.
inline std::size_t chunkCount(std::size_t count, std::size_t grain)
{
  return (count + grain - 1) / grain;
}

/// Calls body(chunk, begin, end) for each chunk [chunk * grain, min((chunk + 1) * grain, count))
/// of [0, count), in parallel. The chunks depend on `grain` alone, not on the number of threads,
/// so results combined chunk by chunk in chunk order are the same on every machine (sums of
/// doubles included). Progress (the fraction of chunks done) is reported on the calling thread
/// only, as BuildProgress requires; when it says stop, BuildAborted leaves the loop there, TBB
/// cancels the chunks not yet started and rethrows it to the caller.
template <class Body>
void forEachChunk(std::size_t count, std::size_t grain, const BuildProgress& progress, const Body& body)
{
  const std::size_t chunks = chunkCount(count, grain);
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<std::size_t> finished{ 0 };
  progress.report(0.0);
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t chunk) {
    body(chunk, chunk * grain, std::min(count, (chunk + 1) * grain));
    const std::size_t done = ++finished;
    if (std::this_thread::get_id() == caller)
    {
      progress.report(static_cast<double>(done) / static_cast<double>(chunks));
    }
  });
  progress.report(1.0);
}

/// The threads this process may run on: its CPU affinity mask honoured (taskset, a batch
/// system's cpuset), unlike std::thread::hardware_concurrency.
inline int availableThreads()
{
  return std::max(1, tbb::info::default_concurrency());
}

/// Runs work(0) .. work(teamSize - 1), each once and at most teamSize at a time, on the threads
/// of `arena` (TBB's pool limited to the team's size; the caller keeps it across frames).
template <class Work>
void runTeam(tbb::task_arena& arena, int teamSize, const Work& work)
{
  arena.execute([&] {
    tbb::parallel_for(
      tbb::blocked_range<int>(0, teamSize, 1),
      [&](const tbb::blocked_range<int>& members) {
        for (int member = members.begin(); member != members.end(); ++member)
        {
          work(member);
        }
      },
      tbb::simple_partitioner());
  });
}

} // namespace sq
