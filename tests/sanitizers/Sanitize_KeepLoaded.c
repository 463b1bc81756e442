/* Preloaded (LD_PRELOAD) into the tests of a CATENA_SANITIZE=address build
 * (cmake/CatenaSanitize.cmake): dlclose() unloads nothing. MPI_Finalize
 * unloads Open MPI's components, and LeakSanitizer names a leak's frames
 * only at exit, so the allocations Open MPI's components never free would be
 * "<unknown module>" and no suppression (lsan.supp) could tell them from
 * Catena's. Not instrumented: it is loaded into python3 and mpirun too. */
int dlclose(void* handle)
{
  (void)handle;
  return 0;
}
