/* command_words.c: splits an inline `!` command into the words of each stage
 * of its pipeline, with the quoting rules of a POSIX shell ('...', "...",
 * backslash) but none of its other syntax: icgrid evaluates the pipeline
 * itself and never hands the line to a shell, so `;`, `&`, redirections,
 * substitutions and wildcards are refused rather than guessed at. */
#include <stdio.h>
#include <string.h>

#include "scene_internal.h"

/* Characters a shell would treat as syntax when unquoted. */
static const char shell_syntax[] = ";&<>`$(){}*?[]~";

static icg_status refuse(icg_error *err, const char *where, char c)
{
    return icg_error_set(err, ICG_ERR_INPUT,
                         "%s: '%c' in an inline command: icgrid evaluates inline commands itself and never "
                         "runs a shell, so shell syntax other than quotes and '|' is not supported "
                         "(quote the word if it is an argument)",
                         where, c);
}

static icg_status next_stage(icg_command *cmd, icg_command_stage **stage, const char *where, icg_error *err)
{
    if ((*stage)->word_count == 0)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: empty stage before '|' in an inline command", where);
    if (cmd->stage_count == ICG_COMMAND_MAX_STAGES)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: inline command has more than %d stages", where,
                             ICG_COMMAND_MAX_STAGES);
    *stage = &cmd->stages[cmd->stage_count++];
    return ICG_OK;
}

icg_status icg_command_split(char *buf, icg_command *cmd, const char *where, icg_error *err)
{
    memset(cmd, 0, sizeof *cmd);
    char *in = buf;
    icg_command_stage *stage = &cmd->stages[0];
    cmd->stage_count = 1;
    icg_status st;
    for (;;) {
        while (*in == ' ' || *in == '\t' || *in == '\r' || *in == '\n')
            in++;
        if (!*in || *in == '#') /* a shell comment runs to the end of the line */
            break;
        if (*in == '|') {
            if ((st = next_stage(cmd, &stage, where, err)))
                return st;
            in++;
            continue;
        }
        if (stage->word_count == ICG_COMMAND_MAX_WORDS)
            return icg_error_set(err, ICG_ERR_INPUT, "%s: a stage of an inline command has more than %d words",
                                 where, ICG_COMMAND_MAX_WORDS);
        /* the word is written back over the line: unquoting only shortens it */
        char *word = in, *out = in;
        while (*in && !strchr(" \t\r\n|", *in)) {
            char c = *in++;
            if (c == '\'') {
                while (*in && *in != '\'')
                    *out++ = *in++;
                if (!*in)
                    return icg_error_set(err, ICG_ERR_INPUT, "%s: unterminated ' in an inline command", where);
                in++;
            } else if (c == '"') {
                while (*in && *in != '"') {
                    if (*in == '\\' && in[1] && strchr("\"\\$`", in[1]))
                        in++;
                    *out++ = *in++;
                }
                if (!*in)
                    return icg_error_set(err, ICG_ERR_INPUT, "%s: unterminated \" in an inline command", where);
                in++;
            } else if (c == '\\') {
                if (*in)
                    *out++ = *in++;
            } else if (strchr(shell_syntax, c)) {
                return refuse(err, where, c);
            } else {
                *out++ = c;
            }
        }
        char sep = *in; /* read before the terminator may overwrite it */
        *out = '\0';
        stage->words[stage->word_count++] = word;
        if (!sep)
            break;
        in++;
        if (sep == '|' && (st = next_stage(cmd, &stage, where, err)))
            return st;
    }
    if (stage->word_count == 0)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: %s inline command", where,
                             cmd->stage_count > 1 ? "'|' at the end of an" : "empty");
    return ICG_OK;
}
