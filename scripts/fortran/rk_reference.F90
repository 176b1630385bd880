! Reference runs of Hairer's DOP853 and DOPRI5 (`dop853.f`, `dopri5.f`, version of April 25,
! 1996) that pin maarco-ode's two Runge-Kutta methods: the Kepler orbit of eccentricity 0.5
! over three periods at rtol 1e-9, atol 1e-12 (ITOL = 0, Hairer's default controller,
! HINIT, HMAX = 1e300), sampled every 0.1 by CONTD8 or CONTD5 (IOUT = 2, dense output of
! every component), written to standard output in the format runtime/ode/tests/data/dop853_fortran.txt
! and dopri5_fortran.txt hold: the counters (accepted steps, all rejected steps:
! NSTEP - NACCPT), the final state, and each sample (time and state). An output time at a
! step's end is that step's solution, as in maarco-ode. Then runs without output: from
! HINIT at rtol 1e-6, 1e-9 and 1e-12 (atol 1e-3 rtol), and from a first step of 2 (10^4
! times too long) at rtol 1e-10, atol 1e-13, whose rejections the step-size factor's lower
! bound shrinks: for each, a line `LABEL_counts` (accepted, all rejected, evaluations:
! IWORK(17)) and a line `LABEL_final` (the state at the end). Its only own code is this driver,
! built once per method (the two codes both define HINIT, so they are not linked together),
! with gfortran 12 at -O2 for baseline x86-64 (no FMA), as the Rust code:
!   gfortran -O2 -cpp -DRK_DOP853 rk_reference.F90 dop853.f -o dop853_reference
!   gfortran -O2 -cpp          rk_reference.F90 dopri5.f -o dopri5_reference
#ifdef RK_DOP853
#define METHOD dop853
#define NAME "DOP853 (dop853.f"
#define CONTD contd8
#define NCON 8
#define NSTAGES 11
#else
#define METHOD dopri5
#define NAME "DOPRI5 (dopri5.f"
#define CONTD contd5
#define NCON 5
#define NSTAGES 8
#endif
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
    double precision, intent(in) :: xold, x, y(n), con(NCON * nd), rpar(*)
    double precision, external :: CONTD
    double precision :: t
    integer :: i
    if (nr == 1) return
    do
      t = k_out * step_out
      if (t > last_out .or. t > x) exit
      if (t == x) then
        write (*, '(a, *(1x, es25.17e3))') 'sample', t, y
      else
        write (*, '(a, *(1x, es25.17e3))') 'sample', t, (CONTD(i, t, con, icomp, nd), i = 1, n)
      end if
      k_out = k_out + 1
    end do
  end subroutine solout
end module kepler

program rk_reference
  use kepler
  implicit none
  integer, parameter :: n = 4, lwork = NSTAGES * n + NCON * n + 21, liwork = n + 21
  double precision :: x, y(n), xend, rtol(1), atol(1), work(lwork), rpar(1)
  integer :: iwork(liwork), ipar(1), idid
  external METHOD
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
  write (*, '(a)') "# Hairer's " // NAME // &
    ", April 25, 1996), driven by scripts/fortran/rk_reference.F90"
  write (*, '(a)') '# (gfortran 12, -O2, baseline x86-64): the Kepler orbit at rtol 1e-9, sampled every 0.1.'
  call METHOD(n, fcn, x, y, xend, rtol, atol, 0, solout, 2, work, lwork, iwork, liwork, &
              rpar, ipar, idid)
  if (idid /= 1) stop 'failed'
  write (*, '(a, 2(1x, i0))') 'counts', iwork(19), iwork(18) - iwork(19)
  write (*, '(a, *(1x, es25.17e3))') 'final', y
  call plain('hinit_1e-6', 1.0d-6, 1.0d-9, 0.0d0)
  call plain('hinit_1e-9', 1.0d-9, 1.0d-12, 0.0d0)
  call plain('hinit_1e-12', 1.0d-12, 1.0d-15, 0.0d0)
  call plain('first_step', 1.0d-10, 1.0d-13, 2.0d0)
contains
  ! One run over the same interval without output, from a first step h0 (0: HINIT).
  subroutine plain(label, rt, at, h0)
    character(*), intent(in) :: label
    double precision, intent(in) :: rt, at, h0
    x = 0.0d0
    y = [1.0d0 - ecc, 0.0d0, 0.0d0, sqrt((1.0d0 + ecc) / (1.0d0 - ecc))]
    rtol = rt
    atol = at
    work = 0.0d0
    work(6) = 1.0d300
    work(7) = h0
    iwork = 0
    iwork(1) = 1000000
    call METHOD(n, fcn, x, y, xend, rtol, atol, 0, solout, 0, work, lwork, iwork, liwork, &
                rpar, ipar, idid)
    if (idid /= 1) stop 'failed'
    write (*, '(a, 3(1x, i0))') label // '_counts', iwork(19), iwork(18) - iwork(19), iwork(17)
    write (*, '(a, *(1x, es25.17e3))') label // '_final', y
  end subroutine plain
end program rk_reference
