/* Runs the authors' cart-pole program (gorobots_edu, archive/morimoto/pole_balancing_2d/rl_rbf_ico)
 * without its OpenGL window: this file stands in for anim.c. cart_pole.c's main() seeds rand(),
 * builds the critic and calls gl_init_anim() and glut_loop(); here gl_init_anim() reads the initial
 * condition and the seed from the command line, and glut_loop() calls simulation_loop() as the GLUT
 * idle loop does, one step a call, until the program ends the run itself (exit(0)).
 *
 *   cart_pole_<learner> X_M THETA_DEG SEED
 *
 * On exit one line goes to stderr: "result ntrial=... reset=... nbasis=... k=... kico=...". */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

extern double initialX, initialTH;
extern int ntrial, reset, nbasis;
extern double k[4], kico[4];
void simulation_loop();

static void report(void)
{
  fflush(stdout);
  fprintf(stderr, "result ntrial=%d reset=%d nbasis=%d k=%.17g,%.17g,%.17g,%.17g kico=%.17g,%.17g,%.17g,%.17g\n",
          ntrial, reset, nbasis, k[0], k[1], k[2], k[3], kico[0], kico[1], kico[2], kico[3]);
}

void gl_init_anim(int argc, char **argv)
{
  if (argc != 4) {
    fprintf(stderr, "usage: %s X_M THETA_DEG SEED\n", argv[0]);
    exit(2);
  }
  initialX = atof(argv[1]);
  initialTH = atof(argv[2]) * M_PI / 180.0;
  srand((unsigned)atoi(argv[3]));  /* after main()'s srand(time(NULL)) */
  atexit(report);
}

void glut_loop(void)
{
  for (;;)
    simulation_loop();
}
