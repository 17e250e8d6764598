// The dependency of broken/missing_dep, built where the loader will not look.
extern "C" __attribute__((visibility("default"))) int vfixtest_absent_answer(void) { return 42; }
