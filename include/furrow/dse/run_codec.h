#pragma once
/// @file
/// The wire form of a run request and of its outcome, for running a
/// study's runs in other processes (the MPI runner). Decode(Encode(x)) == x
/// field for field and bit for bit: every double travels as its IEEE-754
/// bits (NaN payloads, -0 and infinities included), every integer and length
/// as 8 little-endian bytes, so a run computed on another host of any byte
/// order reports exactly what it would have reported here.

#include <string>

#include "furrow/dse/study.h"

namespace furrow {

/// The bytes of a request (all fields of RunRequest).
std::string EncodeRunRequest(const RunRequest& request);
/// Reads EncodeRunRequest's bytes; throws std::runtime_error naming the
/// field when they are truncated or malformed.
RunRequest DecodeRunRequest(const std::string& bytes);

/// The bytes of an outcome (all fields of RunOutcome).
std::string EncodeRunOutcome(const RunOutcome& outcome);
/// Reads EncodeRunOutcome's bytes; throws std::runtime_error naming the
/// field when they are truncated or malformed.
RunOutcome DecodeRunOutcome(const std::string& bytes);

}  // namespace furrow
