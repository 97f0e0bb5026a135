/* cli_fuzz.h - forced into the tools' sources when they are built into the
 * CLI fuzz harness: usage errors return to the harness instead of exiting,
 * and the tools stop after parsing and validation. */
#if defined(__GNUC__)
__attribute__((noreturn))
#endif
void cli_fuzz_exit(int code);
#define CLI_EXIT(code) cli_fuzz_exit(code)
#define JDT_CLI_PARSE_ONLY 1
