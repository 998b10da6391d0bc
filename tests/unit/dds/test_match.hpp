// Before a test writes a sample it waits for: both sides of the match.
//
// Fast DDS matches a writer to a reader and the reader to the writer
// independently (each participant learns of the other's endpoint on its
// own). A writer sends only to readers it has matched, and a reader keeps
// only samples of writers it has matched: a best-effort sample (and a
// volatile one the writer sent before it matched the reader) is lost when
// one side is not there yet; a reliable one waits for a repair, seconds with
// the default heartbeat. One side's wait is not enough.
#pragma once

#include <algorithm>
#include <chrono>

namespace visform::dds::test {

// Endpoints of this process: true once `writer` has matched a reader and
// `reader` a writer (bounded by `timeout` together). Writer: anything with
// waitForReaders (dds::Writer, dds::StatusWriter); reader: dds::Reader.
template <class WriterT, class ReaderT>
bool matchedBothWays(const WriterT& writer, const ReaderT& reader, std::chrono::milliseconds timeout) {
  using std::chrono::milliseconds;
  const auto end = std::chrono::steady_clock::now() + timeout;
  if (!writer.waitForReaders(1, timeout)) return false;
  const auto left = std::chrono::duration_cast<milliseconds>(end - std::chrono::steady_clock::now());
  return reader.waitForWriters(1, std::max(left, milliseconds(0)));
}

// The other side in another process (a service under test): its reader's
// match cannot be seen from here, so, as the lockstep world does, `send`
// (the same sample again) every `period` until `answer(period)` (waits up
// to that long) returns an answer; an empty one after `timeout`.
template <class Send, class Answer>
auto untilAnswered(Send send, Answer answer, std::chrono::milliseconds timeout,
                   std::chrono::milliseconds period = std::chrono::milliseconds(500)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    send();
    if (auto a = answer(period)) return a;
    if (std::chrono::steady_clock::now() >= end) return decltype(answer(period)){};
  }
}

}  // namespace visform::dds::test
