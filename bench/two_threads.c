/* The machine's own gain from a second thread on a short job, the yardstick of
   bench/prospero_bench.py: a fixed amount of arithmetic (no memory traffic) done by one
   thread, then split between two started at that moment, as a command's parallel phase is.
   Prints both times in ms. On a virtual machine the second vCPU, idle before, may share a
   physical core with the first for its first milliseconds.
   usage: two_threads ITERATIONS   (gcc -O2 -pthread two_threads.c) */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static volatile double sink;

static void *work(void *arg) {
  long n = *(long *)arg;
  double x = 1;
  for (long i = 0; i < n; ++i) x = x * 1.0000001 + 1e-9;
  sink = x;
  return NULL;
}

int main(int argc, char **argv) {
  long n = argc > 1 ? atol(argv[1]) : 9000000, half = n / 2;
  double t0 = now_ms();
  work(&n);
  double one = now_ms() - t0;
  pthread_t other;
  t0 = now_ms();
  pthread_create(&other, NULL, work, &half);
  work(&half);
  pthread_join(other, NULL);
  double two = now_ms() - t0;
  printf("%.3f %.3f\n", one, two);
  return 0;
}
