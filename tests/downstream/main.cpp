#if __has_include(<ccr/ccr.hpp>)
#include <ccr/ccr.hpp>
#endif
#include <ccr/version.hpp>

#include <cstdio>

int main() {
  std::printf("ccr %s\n", CCR_VERSION_STRING);
  return 0;
}
