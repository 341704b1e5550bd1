// Shared CppUTest main. CppUTest's own new/delete leak checker is switched off: OpenCV and
// libstdc++ keep process-lifetime caches that it would report as leaks. Leaks are checked
// with LeakSanitizer instead (make test SANITIZE=address,undefined).
#include <CppUTest/CommandLineTestRunner.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>

int main(int argc, char** argv) {
  MemoryLeakWarningPlugin::turnOffNewDeleteOverloads();
  return CommandLineTestRunner::RunAllTests(argc, argv);
}
