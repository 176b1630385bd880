! Reference run of Hairer's DOPRI5 (`dopri5.f`, version of April 25, 1996) that pins
! maarco-ode's DOPRI5 dense output: the Kepler orbit of eccentricity 0.5 over three periods
! at rtol 1e-9, atol 1e-12 (ITOL = 0, Hairer's default controller, HINIT, HMAX = 1e300),
! sampled every 0.1 by CONTD5 (IOUT = 2, dense output of every component), written to
! standard output in the format runtime/ode/tests/data/dopri5_dense.txt holds: the counters
! (accepted steps, all rejected steps: NSTEP - NACCPT), the final state, and each sample
! (time and state). An output time at a step's end is that step's solution, as in
! maarco-ode. Its only own code is this driver; `dopri5.f` is linked with it, compiled
! with gfortran 12 at -O2 for baseline x86-64 (no FMA), as the Rust code.
module kepler
  implicit none
  double precision, parameter :: ecc = 0.5d0
  double precision :: next_out = 0.1d0, step_out = 0.1d0, last_out
  integer :: k_out = 1
contains
  subroutine fcn(n, t, y, yp, rpar, ipar)
    integer, intent(in) :: n, ipar(*)
    double precision, intent(in) :: t, y(n), rpar(*)
    double precision, intent(out) :: yp(n)
    double precision :: r3
    r3 = (y(1) * y(1) + y(2) * y(2))**1.5d0
    yp(1:4) = [y(3), y(4), -y(1) / r3, -y(2) / r3]
  end subroutine fcn

  subroutine solout(nr, xold, x, y, n, con, icomp, nd, rpar, ipar, irtrn)
    integer, intent(in) :: nr, n, nd, icomp(nd), ipar(*)
    integer, intent(inout) :: irtrn
    double precision, intent(in) :: xold, x, y(n), con(5 * nd), rpar(*)
    double precision, external :: contd5
    double precision :: t
    integer :: i
    if (nr == 1) return
    do
      t = k_out * step_out
      if (t > last_out .or. t > x) exit
      if (t == x) then
        write (*, '(a, *(1x, es25.17e3))') 'sample', t, y
      else
        write (*, '(a, *(1x, es25.17e3))') 'sample', t, (contd5(i, t, con, icomp, nd), i = 1, n)
      end if
      k_out = k_out + 1
    end do
  end subroutine solout
end module kepler

program dopri5_reference
  use kepler
  implicit none
  integer, parameter :: n = 4, lwork = 8 * n + 5 * n + 21, liwork = n + 21
  double precision :: x, y(n), xend, rtol(1), atol(1), work(lwork), rpar(1)
  integer :: iwork(liwork), ipar(1), idid
  external dopri5
  x = 0.0d0
  y = [1.0d0 - ecc, 0.0d0, 0.0d0, sqrt((1.0d0 + ecc) / (1.0d0 - ecc))]
  xend = 6.0d0 * 4.0d0 * atan(1.0d0)
  last_out = 18.8d0
  rtol = 1.0d-9
  atol = 1.0d-12
  work = 0.0d0
  work(6) = 1.0d300
  iwork = 0
  iwork(1) = 1000000
  iwork(5) = n
  write (*, '(a)') "# Hairer's DOPRI5 (dopri5.f, April 25, 1996), driven by scripts/fortran/dopri5_reference.f90"
  write (*, '(a)') '# (gfortran 12, -O2, baseline x86-64): the Kepler orbit at rtol 1e-9, sampled every 0.1.'
  call dopri5(n, fcn, x, y, xend, rtol, atol, 0, solout, 2, work, lwork, iwork, liwork, &
              rpar, ipar, idid)
  if (idid /= 1) stop 'DOPRI5 failed'
  write (*, '(a, 2(1x, i0))') 'counts', iwork(19), iwork(18) - iwork(19)
  write (*, '(a, *(1x, es25.17e3))') 'final', y
end program dopri5_reference
