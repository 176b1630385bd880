! Reference runs of Shampine & Gordon's STEP (netlib `ode.f`, the code of their book
! "Computer Solution of Ordinary Differential Equations", 1975) that pin maarco-ode's
! Adams method: for each fixed problem, the size and order of every accepted step, the
! counters and the final state, written to standard output in the format
! runtime/ode/tests/data/adams_step.txt holds.
!
! STEP is driven the way maarco-ode drives its transcription (runtime/ode/src/adams.rs),
! not by DE, so that the step and order sequence is STEP's own:
! - the error test is STEP's with eps = 1 and the weights wt(l) = sqrt(n) (atol +
!   rtol |y(l)|), recomputed before every step: STEP's weighted L2 norm is then maarco's
!   RMS norm against 1;
! - the first step is at most the whole interval (no output times here);
! - a step that would end within 1 % of the end is stretched or cut to end on it
!   (Hairer's rule, where DE integrates past the end and interpolates).
! Its only own code is this driver; `ode.f` and a `d1mach` (machine epsilon) are linked
! with it, compiled with gfortran 12 at -O2 for baseline x86-64 (no FMA), as the Rust code.
module problems
  implicit none
  integer :: which = 0, nfe = 0
  double precision, parameter :: ecc = 0.5d0
contains
  subroutine f(t, y, yp)
    double precision, intent(in) :: t, y(*)
    double precision, intent(out) :: yp(*)
    double precision :: r3
    nfe = nfe + 1
    select case (which)
    case (1) ! Kepler orbit, eccentricity 0.5
      r3 = (y(1) * y(1) + y(2) * y(2))**1.5d0
      yp(1:4) = [y(3), y(4), -y(1) / r3, -y(2) / r3]
    case (2) ! forced damped oscillator
      yp(1) = y(2)
      yp(2) = -4.0d0 * y(1) - 0.3d0 * y(2) + sin(1.7d0 * t)
    case (3) ! oscillator with quadratic drag: a kink at every turning point
      yp(1) = y(2)
      yp(2) = -y(1) - 0.5d0 * abs(y(2)) * y(2)
    case (4) ! oscillator under a square wave: a discontinuous right-hand side
      yp(1) = y(2)
      yp(2) = -y(1) + sign(1.0d0, sin(2.0d0 * t))
    case (5) ! a triangle wave and a decay: a kink of the solution every 0.16
      yp(1) = sign(1.0d0, sin(20.0d0 * t))
      yp(2) = -y(2)
    case (6) ! van der Pol, mu = 1 (at a loose tolerance: low and middle orders)
      yp(1) = y(2)
      yp(2) = (1.0d0 - y(1) * y(1)) * y(2) - y(1)
    case (7) ! van der Pol, mu = 3
      yp(1) = y(2)
      yp(2) = 3.0d0 * (1.0d0 - y(1) * y(1)) * y(2) - y(1)
    end select
  end subroutine f
end module problems

program adams_reference
  use problems
  implicit none
  double precision :: pi
  pi = 4.0d0 * atan(1.0d0)
  write (*, '(a)') "# Shampine & Gordon's STEP (netlib ode.f), driven by scripts/fortran/adams_reference.f90"
  write (*, '(a)') "# (gfortran 12, -O2, baseline x86-64); after each case's header, one line per accepted"
  write (*, '(a)') "# step: its size and order."
  call run('kepler_1e-9', 1, 4, [1.0d0 - ecc, 0.0d0, 0.0d0, sqrt((1.0d0 + ecc) / (1.0d0 - ecc))], &
           6.0d0 * pi, 1.0d-9, 1.0d-12)
  call run('forced_3e-9', 2, 2, [0.5d0, 0.0d0, 0.0d0, 0.0d0], 30.0d0, 3.0d-9, 3.0d-12)
  call run('drag_5e-12', 3, 2, [1.0d0, 0.0d0, 0.0d0, 0.0d0], 20.0d0, 5.0d-12, 5.0d-15)
  call run('kepler_1e-3', 1, 4, [1.0d0 - ecc, 0.0d0, 0.0d0, sqrt((1.0d0 + ecc) / (1.0d0 - ecc))], &
           6.0d0 * pi, 1.0d-3, 1.0d-6)
  call run('square_1e-8', 4, 2, [0.0d0, 0.0d0, 0.0d0, 0.0d0], 10.0d0, 1.0d-8, 1.0d-11)
  ! Until 2.3: at 2.349 a step after four failures (sized by STEP to meet the tolerance
  ! exactly) ties with it to rounding, which the two codes round differently.
  call run('triangle_1e-6', 5, 2, [0.0d0, 1.0d0, 0.0d0, 0.0d0], 2.3d0, 1.0d-6, 1.0d-9)
  ! Loose tolerances: orders 3 to 8, steps shrinking by the estimate's rule.
  call run('vdp1_1e-4', 6, 2, [2.0d0, 0.0d0, 0.0d0, 0.0d0], 20.0d0, 1.0d-4, 1.0d-7)
  call run('vdp3_1e-4', 7, 2, [2.0d0, 0.0d0, 0.0d0, 0.0d0], 20.0d0, 1.0d-4, 1.0d-7)
contains
  subroutine run(name, problem, n, y0, t_end, rtol, atol)
    character(*), intent(in) :: name
    integer, intent(in) :: problem, n
    double precision, intent(in) :: y0(4), t_end, rtol, atol
    double precision :: x, y(n), h, eps, wt(n), hold, phi(n, 16), p(n), yp(n), psi(12)
    double precision :: alpha(12), beta(12), sig(13), v(12), w(12), g(13)
    double precision :: hs(100000), hreq
    integer :: ks(100000), k, kold, ns, nacc, nrej, i
    logical :: start, crash, phase1, nornd, last
    external step
    which = problem
    nfe = 0
    x = 0.0d0
    y = y0(1:n)
    h = t_end
    start = .true.
    nacc = 0
    do
      last = x + 1.01d0 * h >= t_end
      if (last) h = t_end - x
      eps = 1.0d0
      wt = sqrt(dble(n)) * (atol + rtol * abs(y))
      hreq = h
      call step(x, y, f, n, h, eps, wt, start, hold, k, kold, crash, phi, p, yp, psi, &
                alpha, beta, sig, v, w, g, phase1, ns, nornd)
      if (crash) stop 'STEP: tolerance too small'
      ! STEP only shrinks a step it rejects: the last step stands if it kept its size.
      last = last .and. hold == hreq
      if (last) x = t_end
      nacc = nacc + 1
      hs(nacc) = hold
      ks(nacc) = kold
      if (last) exit
    end do
    ! Evaluations: one at the start, one per attempt, one more per accepted step.
    nrej = nfe - 1 - 2 * nacc
    write (*, '(a, a)') 'case ', name
    write (*, '(a, 2(1x, es25.17e3))') 'tolerances', rtol, atol
    write (*, '(a, 1x, es25.17e3)') 't_end', t_end
    write (*, '(a, 3(1x, i0))') 'counts', nacc, nrej, nfe
    write (*, '(a, *(1x, es25.17e3))') 'final', y
    do i = 1, nacc
      write (*, '(es25.17e3, 1x, i0)') hs(i), ks(i)
    end do
  end subroutine run
end program adams_reference
