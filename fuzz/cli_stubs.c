/*
 * What the fuzz and replay builds take from cli/main.c without linking it (main.c holds main()
 * and the generated command table): cli_is_command(), for the case-file parser's sections.
 * Weak, so a build that links the real one uses it. WRSIM_FUZZ_COMMANDS is the list of
 * subcommands, made by fuzz/CMakeLists.txt from the cli/cmd_*.c file names as the CLI's table is.
 */
#include <string.h>

int cli_is_command(const char *name);

__attribute__((weak)) int cli_is_command(const char *name)
{
    static const char *const cmds[] = {WRSIM_FUZZ_COMMANDS};
    for (size_t i = 0; name && i < sizeof cmds / sizeof *cmds; i++)
        if (!strcmp(name, cmds[i])) return 1;
    return 0;
}
