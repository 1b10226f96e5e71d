/* cmdparse.h - the designer's ':' command line as words: which command,
 * its arguments, and what the word under the cursor completes to.
 *
 * Owns nothing: every function works in the caller's buffer (cutting words
 * in place with NULs) or fills the caller's structures; the returned
 * pointers point into that buffer (cmdparse_nudge writes the caller's
 * OUT).  No terminal code, no readline: the
 * designer's commands.c and cmdline.c act on what these return, and
 * tests/test_cmdparse.c checks them on their own (doc/designer.md §3).
 */
#ifndef ZMP_TUI_CMDPARSE_H
#define ZMP_TUI_CMDPARSE_H

#include <stddef.h>

/* The ':' commands, in the order help and completion list them. */
typedef enum {
	CMD_SET = 0, CMD_PAYLOAD, CMD_LOAD, CMD_VARIANT, CMD_DROP, CMD_SWAP, CMD_RELOAD,
	CMD_RUN, CMD_SAVE, CMD_W, CMD_EXPORT, CMD_EXPORT_FORCE, CMD_HELP, CMD_Q,
	CMD_Q_FORCE, CMD_QUIT, CMD_WQ, CMD_STUDY,
	CMD_MEASURED, CMD_MANOEUVRE, CMD_FMVSS126,
	CMD_SENSITIVITY, CMD_OPTIMISE, CMD_FIT,
	CMD_VIEW, CMD_TYRE,
	CMD_COUNT
} cmd_id;

const char *cmdparse_name(int i);          /* NULL past the end */
int cmdparse_lookup(const char *name);     /* cmd_id, or -1 */


/* LINE (modified): leading blanks and ':'s dropped, the command word cut
 * off into *NAME (NULL: an empty line) and *ARGS left at the rest. */
void cmdparse_split(char *line, char **name, char **args);

/* ':set KEY VALUE [UNIT]': 0 with KEY and VALUE (trimmed, and a value
 * quoted whole - "Truck #2" - without its quotes), -1: usage. */
int cmdparse_set(char *args, char **key, char **value);
/* VALUE without the quotes around it, when one pair of " or ' encloses it
 * whole (what a user types for a name with blanks or '#'); in place. */
char *cmdparse_unquote(char *value);

/* ':payload add NAME ASSIGNMENTS' / ':payload rm|remove NAME'. */
typedef enum { PAYLOAD_BAD = 0, PAYLOAD_ADD, PAYLOAD_RM } payload_verb;
payload_verb cmdparse_payload(char *args, char **name, char **assign);

/* The single argument of ':load FILE', ':w FILE', ':export DIR' (trimmed,
 * may hold blanks); "" when none was given. */
char *cmdparse_arg(char *args);

/* What the word being completed is: LINE's first START bytes are the
 * words before it. */
typedef enum {
	COMP_NONE = 0,
	COMP_COMMAND,          /* a command name */
	COMP_FILE,             /* a file name (:load, :variant, :save, :w) */
	COMP_DIR,              /* a folder (:export, :export!) */
	COMP_KEY,              /* a parameter key (:set KEY) */
	COMP_PAYLOAD_VERB,     /* add / rm */
	COMP_PAYLOAD_NAME,     /* a payload of the shown config (:payload rm) */
	COMP_PAYLOAD_ASSIGN,   /* mass= x= ... (:payload add NAME ...) */
	COMP_VIEW,             /* a view's name (:view NAME; the view table) */
	COMP_VALUE,            /* a word key's word (:set model yawroll-mf) */
	COMP_MANOEUVRE,        /* a manoeuvre's name (:manoeuvre fishhook) */
	COMP_MEASURED,         /* 'off' or a log's file name (:measured) */
	COMP_SENS_OPTION,      /* --simulated (:sensitivity) */
	COMP_OBJECTIVE,        /* min:METRIC / max:METRIC (:optimise) */
	COMP_OPT_OPTION,       /* --free --constraint --band --write-variant */
	COMP_FREE_KEY,         /* KEY= after --free */
	COMP_FIT_KEY,          /* the keys to fit (:fit KEY) */
	COMP_FIT_OPTION,       /* --measured --max-iterations (:fit) */
	COMP_KINDS             /* how many kinds there are (not a kind) */
} comp_kind;
comp_kind cmdparse_complete(const char *line, size_t start);
/* Word N (0: the command) of LINE's first START bytes into BUF ("" when
 * there are fewer); what COMP_VALUE completes needs the key, word 1. */
void cmdparse_word(const char *line, size_t start, int n, char *buf, size_t len);

/* The six assignments ':payload add' takes, for completion. */
const char *cmdparse_payload_key(int i);   /* NULL past the end */

/* The display column of byte offset POINT in BUF (UTF-8 in the current
 * locale; a byte that does not decode counts one column). */
int cmdparse_columns(const char *buf, int point);

/* The +/- nudge of a numeric value VAL as config_get_text() writes it
 * ("2553 kg"): DIR (+1/-1) times about 1 % of it rounded to a power of
 * ten, the result snapped to a multiple of that step so the numbers stay
 * readable (2553 kg -> 2560 kg, 0.747 m -> 0.76 m); integers by 1; the unit
 * is kept.  The text to set goes to OUT; -1 when
 * VAL does not start with a number or the nudge would not be finite (near
 * the double's ends). */
int cmdparse_nudge(const char *val, int is_integer, int dir, char *out, size_t len);

#endif
