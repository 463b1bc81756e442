#pragma once
/// \file Spatial_Assert.hpp
/// CATENA_ASSERT(condition, message): an internal invariant, checked in
/// builds with CATENA_CHECKS defined (Debug builds, and the sanitizer job's
/// build: -DCATENA_CHECKS=ON) and compiled out otherwise, so that release
/// evaluations pay nothing. A failed check throws std::logic_error naming
/// the condition, the message, the file and the line: it is a bug in
/// Catena, never a user's input (those are checked where they are read, in
/// every build). Use it in Catena's own sources only (its targets define
/// CATENA_CHECKS privately; a consumer's build does not).
#include <stdexcept>
#include <string>

namespace catena {

[[noreturn]] inline void assertionFailed(const char* condition, const std::string& message, const char* file, int line)
{
  throw std::logic_error(std::string("Catena internal check failed: ") + condition + " (" + message + ") at " + file +
                         ":" + std::to_string(line));
}

}  // namespace catena

#if defined(CATENA_CHECKS)
#define CATENA_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0) : ::catena::assertionFailed(#condition, (message), __FILE__, __LINE__))
#define CATENA_CHECKS_ON 1
#else
#define CATENA_ASSERT(condition, message) static_cast<void>(sizeof(condition))
#define CATENA_CHECKS_ON 0
#endif
