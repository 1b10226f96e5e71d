/* views.c - the designer's right-hand views as one table (tui_int.h,
 * TUI_VIEWS; doc/designer.md §2.2): what ':view NAME', the view keys, the
 * status line and the help know about each view comes from its row, and
 * draw_screen() draws the row of t->view.  tui_set_view() (tui.c) is the
 * one place t->view changes.
 *
 * Owns nothing: the table is constant.
 */
#include "tui/tui_int.h"
#include "tui/draw_int.h"

#include <string.h>

#define TUI_VIEW_ROW(id, nm, hk, dr, ky, rd, hl) \
	[VIEW_##id] = { .name = nm, .hotkey = hk, .draw = dr, .key = ky, .ready = rd, .help = hl },
const tui_view tui_views[VIEW_COUNT] = { TUI_VIEWS(TUI_VIEW_ROW) };
#undef TUI_VIEW_ROW

int
view_lookup(const char *name)
{
	for (int v = 0; v < VIEW_COUNT; v++)
		if (strcmp(tui_views[v].name, name) == 0)
			return v;
	return -1;
}

int
view_for_hotkey(int cur, int hotkey)
{
	int first = -1;
	if (hotkey == 0)
		return -1;
	for (int v = 0; v < VIEW_COUNT; v++)
		if (tui_views[v].hotkey == hotkey && first < 0)
			first = v;
	if (first < 0)
		return -1;
	if (cur < 0 || cur >= VIEW_COUNT || tui_views[cur].hotkey != hotkey)
		return first;   /* from any other view: the first of the key's */
	for (int v = cur + 1; v < VIEW_COUNT; v++)
		if (tui_views[v].hotkey == hotkey)
			return v;
	return VIEW_BODE;   /* after the last: back to the Bode plots */
}

const char *
view_needs_sweep(const tui *t)
{
	return t->ses.c[SES_BASE].have_res ? NULL
	       : "the baseline has no results (Esc: the Bode plots say why)";
}
