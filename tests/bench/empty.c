/* empty - the floor of a whole-process time on this machine (make bench):
 * built twice, bare and linked against GSL (tests/bench.sh), so the
 * benchmark can say how much of a run is process start-up alone. */
int
main(void)
{
	return 0;
}
