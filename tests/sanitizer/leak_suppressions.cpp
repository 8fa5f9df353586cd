// LeakSanitizer's suppressions, built into every program of a COHESIM_SANITIZE build: allocations that Mesa's
// off-screen GL (OSMesaMakeCurrent and its driver) keeps until the process ends, outside cohesim. Their tally
// is not printed, so that a refused input still gets its one line.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
