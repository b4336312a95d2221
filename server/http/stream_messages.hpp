#pragma once
/// The WebSocket messages of a run that is no longer live, built from what the run service read
/// from the store, in the shape the live stream uses:
///   {"type":"hello","run":{...config,"id","status"},"columns":[...],"history":[[...],...],"events":[...]}
///   {"type":"end","status":...,"metrics":{...},"reason"?}

#include <string>

#include "service/run_service.hpp"

namespace octosim::http {

std::string stored_hello(const service::StoredStream& stored);
std::string stored_end(const store::RunRecord& run);

}  // namespace octosim::http
