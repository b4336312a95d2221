#pragma once
/// The WebSocket messages of a run that is no longer live, built from the store in the shape
/// the engine uses for live runs:
///   {"type":"hello","run":{...config,"id","status"},"columns":[...],"history":[[...],...]}
///   {"type":"end","status":...,"metrics":{...}}

#include <optional>
#include <string>

#include "store/reader_pool.hpp"
#include "store/records.hpp"

namespace octosim::http {

std::string stored_hello(const store::RunRecord& run, const store::TelemetryChunk& history);
std::string stored_end(const store::RunRecord& run);

struct StoredStream {
  store::RunStatus status;
  std::string hello;
  std::string end;  // empty while the run is unfinished in the store
};
/// Reads a run and its history (thinned to at most `max_rows`); nullopt when there is no such run.
std::optional<StoredStream> load_stored_stream(store::ReaderPool& readers, const std::string& id,
                                               int max_rows);

}  // namespace octosim::http
