/* Included before the program's sources (gcc -include): stdio.h first, then printf compiled out. The
 * program prints a dozen lines a step to the console; a long run took an hour of formatting. */
#include <stdio.h>
#define printf(...) ((void)0)
