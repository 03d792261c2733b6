#pragma once
// The physics of a case as a fingerprint a checkpoint keeps: sorted "key = value" lines of the
// case file's YAML tree, numbers in one canonical form, without what a restart may change on
// purpose (description, time.end_time, time.max_steps, output, checkpoint, probes), plus a
// checksum of each particle file a body reads. A restart whose case gives another fingerprint
// is refused with the keys that differ.
#include "CaseReader.hpp"

#include <string>
#include <vector>

namespace tlsph
{
struct DynamicsCase;

std::string casePhysics(CaseNode const& root, DynamicsCase const& c);
// The differences between two fingerprints, one "key: saved -> now" line each.
std::vector<std::string> physicsDifferences(std::string const& saved, std::string const& now);
// The keys a restart may change (documented in docs/case-format.md).
std::vector<std::string> restartMayChange();
} // namespace tlsph
