#pragma once
// A printf-formatted line of a run's log (RunObserver::log), checked by the compiler like printf.

#include <cstdarg>
#include <cstdio>
#include <string>

namespace grt {

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
inline std::string
log_line(const char* format, ...) {
  std::va_list arguments;
  va_start(arguments, format);
  std::va_list measuring;
  va_copy(measuring, arguments);
  const int length = std::vsnprintf(nullptr, 0, format, measuring);
  va_end(measuring);
  std::string line(length > 0 ? std::size_t(length) : 0, '\0');
  if (length > 0) std::vsnprintf(line.data(), line.size() + 1, format, arguments);
  va_end(arguments);
  return line;
}

}  // namespace grt
