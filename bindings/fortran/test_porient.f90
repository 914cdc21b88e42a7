! Fortran binding test (issue 8) on the Oxford VGG Model House: DLT of view 0 from the
! measured 3D-2D points, decomposition of the result into K, R, X0, and F of views 0 and 1,
! each checked another way (reprojection RMS against the given cameras, recomposition,
! epipolar distances), plus bad input and optional (NULL) arguments.
! Matrices are row-major as in C: a 3×4 P is the Fortran array P(4,3), P(j,i) = P_ij.
program test_porient
  use porient
  implicit none
  integer, parameter :: dp = c_double
  character(len=1024) :: dir
  character(len=:), allocatable :: base
  real(dp), allocatable :: Xw(:,:), c0(:,:), c1(:,:), x(:,:), XX(:,:), xp(:,:), x1(:,:), x2(:,:)
  integer, allocatable :: idx(:,:)
  real(dp) :: P0(4,3), P1(4,3), P(4,3), Pr(4,3), K(3,3), R(3,3), X0(3), F(3,3), Fp(3,3), e1(3)
  real(dp) :: rms_dlt, rms_given, rms_f, rms_fp, d, s
  integer(c_int) :: st
  integer :: n, m, i, j, npass = 0, nfail = 0

  call get_environment_variable('PORIENT_TEST_DATA', dir)
  if (len_trim(dir) == 0) dir = 'tests/data'
  base = trim(dir)//'/vgg/model_house/'
  call read_matrix(base//'3D/house.p3d', 3, Xw)
  call read_matrix(base//'2D/house.000.corners', 2, c0)
  call read_matrix(base//'2D/house.001.corners', 2, c1)
  call read_nview(base//'2D/house.nview-corners', size(Xw, 2), 10, idx)
  call read_P(base//'3D/house.000.P', P0)
  call read_P(base//'3D/house.001.P', P1)

  ! ---- DLT of view 0 (n×3 image points = x(3,n), n×4 object points = XX(4,n)) ----
  n = count(idx(1, :) >= 0)
  allocate(x(3, n), XX(4, n), xp(3, n))
  j = 0
  do i = 1, size(Xw, 2)
    if (idx(1, i) < 0) cycle
    j = j + 1
    x(:, j) = [c0(:, idx(1, i) + 1), 1.0_dp]
    XX(:, j) = [Xw(:, i), 1.0_dp]
  end do
  st = po_dlt(int(n, c_size_t), x, XX, P)
  call check(st == PO_OK, 'po_dlt returns PO_OK')
  rms_dlt = reproj_rms(P, n, XX, x)
  rms_given = reproj_rms(P0, n, XX, x)
  print '(a, i0, a, f7.4, a, f7.4, a)', 'view 0: ', n, ' points, RMS DLT ', rms_dlt, &
      ' px, given P ', rms_given, ' px'
  ! the linear DLT cannot beat the bundle-adjusted P by much, nor be much worse (0.01 px)
  call check(rms_dlt < 1.0_dp .and. abs(rms_dlt - rms_given) < 0.05_dp, 'DLT reprojection RMS')
  call check(abs(sqrt(sum(P**2)) - 1.0_dp) < 1e-12_dp, 'DLT P has unit norm')

  ! ---- decomposition P = λ K R [I | −X0], checked by recomposing ----
  st = po_decompose_krx(P, K, R, X0)
  call check(st == PO_OK, 'po_decompose_krx returns PO_OK')
  ! K(j,i) is the C entry K_ij: upper triangular in C is K(1,2) = K(1,3) = K(2,3) = 0 here
  call check(abs(K(3,3) - 1.0_dp) < 1e-15_dp .and. K(1,1) > 0 .and. K(2,2) > 0 .and. &
      max(abs(K(1,2)), abs(K(1,3)), abs(K(2,3))) < tiny(1.0_dp), 'K upper triangular, K33 = 1')
  call check(maxval(abs(matmul(transpose(R), R) - eye3())) < 1e-12_dp, 'R orthogonal')
  call check(abs(det3(R) - 1.0_dp) < 1e-12_dp, 'det R = +1')
  call po_compose_krx(K, R, X0, Pr)
  s = sqrt(sum(Pr**2))
  if (sum(Pr * P) < 0) s = -s
  call check(maxval(abs(Pr / s - P)) < 1e-10_dp, 'K R [I | -X0] reproduces P')
  ! the centre is the null vector of P: P [X0; 1] = 0 (row i of C P is column P(:,i))
  call check(maxval(abs(matmul([X0, 1.0_dp], P))) < 1e-10_dp * maxval(abs(P)) * &
      maxval(abs(X0)), 'P [X0; 1] = 0')

  ! ---- F of views 0 and 1: x1ᵀ F x2 = 0 ----
  m = count(idx(1, :) >= 0 .and. idx(2, :) >= 0)
  allocate(x1(3, m), x2(3, m))
  j = 0
  do i = 1, size(Xw, 2)
    if (idx(1, i) < 0 .or. idx(2, i) < 0) cycle
    j = j + 1
    x1(:, j) = [c0(:, idx(1, i) + 1), 1.0_dp]
    x2(:, j) = [c1(:, idx(2, i) + 1), 1.0_dp]
  end do
  st = po_fundamental_8pt(int(m, c_size_t), x1, x2, F)
  call check(st == PO_OK, 'po_fundamental_8pt returns PO_OK')
  st = po_fundamental_from_projections(P0, P1, Fp)
  call check(st == PO_OK, 'po_fundamental_from_projections returns PO_OK')
  rms_f = epipolar_rms(F, m, x1, x2)
  rms_fp = epipolar_rms(Fp, m, x1, x2)
  print '(a, i0, a, f7.4, a, f7.4, a)', 'views 0-1: ', m, ' points, epipolar RMS 8-point ', &
      rms_f, ' px, from the given P ', rms_fp, ' px'
  call check(rms_f < 1.0_dp .and. rms_f <= rms_fp + 0.05_dp, '8-point epipolar RMS')
  call check(abs(det3(F)) < 1e-12_dp, 'F has rank 2')
  ! an optional output left out (NULL in C): only e1, with e1ᵀ F = 0
  st = po_epipoles_from_fundamental(F, e1=e1)
  call check(st == PO_OK .and. maxval(abs(matmul(F, e1))) < 1e-12_dp, &
      'po_epipoles_from_fundamental without e2: e1ᵀ F = 0')

  ! ---- bad input and strings ----
  st = po_dlt(3_c_size_t, x, XX, P)
  call check(st == PO_ETOOFEW, 'po_dlt with 3 points: PO_ETOOFEW')
  x(1, 1) = ieee_nan()
  st = po_dlt(int(n, c_size_t), x, XX, P)
  call check(st == PO_ENONFINITE, 'po_dlt with a NaN: PO_ENONFINITE')
  call check(len(po_c_string(po_strerror(PO_ETOOFEW))) > 0, 'po_strerror gives a message')
  call check(po_c_string(po_version()) == int_str(PO_VERSION_MAJOR)//'.'// &
      int_str(PO_VERSION_MINOR)//'.'//int_str(PO_VERSION_PATCH), 'po_version matches the header')

  ! main-program variables are not deallocated at the end (LeakSanitizer would say so)
  deallocate(Xw, c0, c1, idx, x, XX, xp, x1, x2, base)
  print '(a, i0, a, i0, a)', 'fortran: ', npass, ' passed, ', nfail, ' failed'
  if (nfail > 0) error stop 1

contains

  subroutine check(ok, what)
    logical, intent(in) :: ok
    character(len=*), intent(in) :: what
    if (ok) then
      npass = npass + 1
    else
      nfail = nfail + 1
      print '(2a)', 'FAIL: ', what
    end if
  end subroutine check

  ! a file of rows of ncol numbers into A(ncol, rows)
  subroutine read_matrix(path, ncol, A)
    character(len=*), intent(in) :: path
    integer, intent(in) :: ncol
    real(dp), allocatable, intent(out) :: A(:,:)
    integer :: u, rows, ios
    real(dp) :: row(ncol)
    open(newunit=u, file=path, status='old', action='read')
    rows = 0
    do
      read(u, *, iostat=ios) row
      if (ios /= 0) exit
      rows = rows + 1
    end do
    allocate(A(ncol, rows))
    rewind(u)
    do rows = 1, size(A, 2)
      read(u, *) A(:, rows)
    end do
    close(u)
  end subroutine read_matrix

  ! nview-corners: row i = 3D point i, column v = 0-based corner index in view v, or * / -1
  subroutine read_nview(path, npts, nviews, ix)
    character(len=*), intent(in) :: path
    integer, intent(in) :: npts, nviews
    integer, allocatable, intent(out) :: ix(:,:)
    character(len=16) :: tok(nviews)
    integer :: u, i, v, ios
    allocate(ix(nviews, npts))
    open(newunit=u, file=path, status='old', action='read')
    do i = 1, npts
      read(u, *) tok
      do v = 1, nviews
        read(tok(v), *, iostat=ios) ix(v, i)
        if (ios /= 0) ix(v, i) = -1
      end do
    end do
    close(u)
  end subroutine read_nview

  ! a VGG .P file: three rows of four; row i of the C matrix is column P(:, i)
  subroutine read_P(path, PP)
    character(len=*), intent(in) :: path
    real(dp), intent(out) :: PP(4,3)
    integer :: u, i
    open(newunit=u, file=path, status='old', action='read')
    do i = 1, 3
      read(u, *) PP(:, i)
    end do
    close(u)
  end subroutine read_P

  real(dp) function reproj_rms(PP, np, Xobj, ximg)
    real(dp), intent(in) :: PP(4,3), Xobj(:,:), ximg(:,:)
    integer, intent(in) :: np
    real(dp) :: proj(3, np)
    integer :: k
    call po_project_points(PP, int(np, c_size_t), Xobj, proj)
    reproj_rms = 0
    do k = 1, np
      reproj_rms = reproj_rms + sum((proj(1:2, k) / proj(3, k) - ximg(1:2, k))**2)
    end do
    reproj_rms = sqrt(reproj_rms / np)
  end function reproj_rms

  real(dp) function epipolar_rms(FF, np, y1, y2)
    real(dp), intent(in) :: FF(3,3), y1(:,:), y2(:,:)
    integer, intent(in) :: np
    integer :: k
    integer(c_int) :: rc
    epipolar_rms = 0
    do k = 1, np
      rc = po_symmetric_epipolar_distance(FF, y1(:, k), y2(:, k), d)
      if (rc /= PO_OK) then
        epipolar_rms = huge(1.0_dp)
        return
      end if
      epipolar_rms = epipolar_rms + d**2
    end do
    epipolar_rms = sqrt(epipolar_rms / np)
  end function epipolar_rms

  function eye3() result(I3)
    real(dp) :: I3(3,3)
    integer :: k
    I3 = 0
    do k = 1, 3
      I3(k, k) = 1
    end do
  end function eye3

  real(dp) function det3(A)
    real(dp), intent(in) :: A(3,3)
    det3 = A(1,1) * (A(2,2) * A(3,3) - A(3,2) * A(2,3)) - A(2,1) * (A(1,2) * A(3,3) - &
        A(3,2) * A(1,3)) + A(3,1) * (A(1,2) * A(2,3) - A(2,2) * A(1,3))
  end function det3

  real(dp) function ieee_nan()
    use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
    ieee_nan = ieee_value(1.0_dp, ieee_quiet_nan)
  end function ieee_nan

  function int_str(k) result(str)
    integer(c_int), intent(in) :: k
    character(len=:), allocatable :: str
    character(len=12) :: buf
    write(buf, '(i0)') k
    str = trim(buf)
  end function int_str

end program test_porient
