// The project's own yardstick for the pair engine, shipped with the harness: a verbatim copy of
// shared/limit/sph1d.c (the workspace's /work/shared/limit/), below this header.
// `gspm performance` (src/performance/c_loop.rs) writes it to a temporary folder, builds it
// with the command of the next line (the one shared/limit/README.md gives) and runs it as
// `./sph1d N h/dx steps` beside gspm's own step.
// build: gcc -O3 -march=x86-64-v3 -mno-fma -o sph1d sph1d.c -lm
// Minimal 1D SPH step (summation density, p/rho^2 momentum, energy, Monaghan AV, cubic spline)
// on a sorted line: an estimate of what the hardware allows per pair interaction.
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <time.h>
static double now(){struct timespec t;clock_gettime(CLOCK_MONOTONIC,&t);return t.tv_sec+1e-9*t.tv_nsec;}
int main(int argc,char**argv){
  int n=argc>1?atoi(argv[1]):6400; double hr=argc>2?atof(argv[2]):6.0; int steps=argc>3?atoi(argv[3]):200;
  double *x=malloc(n*8),*v=malloc(n*8),*m=malloc(n*8),*rho=malloc(n*8),*e=malloc(n*8),*p=malloc(n*8),*c=malloc(n*8);
  double *a=malloc(n*8),*de=malloc(n*8),*pr=malloc(n*8),*irho=malloc(n*8);
  double dx=1.0/n,h=hr*dx,ih=1.0/h,sup=2*h,g=1.4,eta2=0.01*h*h;
  for(int i=0;i<n;i++){x[i]=i*dx;v[i]=0.01*sin(6.28*x[i]);m[i]=dx;e[i]=2.5-0.5*(x[i]>0.5);}
  long pairs=0; double t0=now();
  for(int s=0;s<steps;s++){
    // density (self term + pairs)
    double w0=ih*2.0/3.0;
    for(int i=0;i<n;i++) rho[i]=m[i]*w0;
    for(int i=0;i<n;i++){ for(int j=i+1;j<n;j++){ double r=x[j]-x[i]; if(r>=sup)break; double q=r*ih;
        double w=q<1? ih*(2.0/3.0-q*q+0.5*q*q*q): ih*(1.0/6.0)*(2-q)*(2-q)*(2-q);
        rho[i]+=m[j]*w; rho[j]+=m[i]*w; pairs++; } }
    for(int i=0;i<n;i++){ irho[i]=1.0/rho[i]; p[i]=(g-1)*rho[i]*e[i]; c[i]=sqrt(g*p[i]*irho[i]); pr[i]=p[i]*irho[i]*irho[i]; a[i]=0; de[i]=0; }
    for(int i=0;i<n;i++){ for(int j=i+1;j<n;j++){ double r=x[j]-x[i]; if(r>=sup)break; double q=r*ih;
        double dw=q<1? ih*ih*(-2*q+1.5*q*q): -0.5*ih*ih*(2-q)*(2-q);   // dW/dr, r = x_j - x_i > 0
        double dwi=-dw;                                                  // dW_ij/dx_i
        double vij=v[i]-v[j], xij=-r, vx=vij*xij, pi=0;
        if(vx<0){ double mu=h*vx/(r*r+eta2); double cb=0.5*(c[i]+c[j]); double rb=2.0/(1.0/irho[i]+1.0/irho[j]); pi=(-cb*mu+mu*mu)/rb; }
        double f=pr[i]+pr[j]+pi;
        a[i]-=m[j]*f*dwi; a[j]+=m[i]*f*dwi;
        de[i]+=0.5*m[j]*f*vij*dwi; de[j]+=0.5*m[i]*f*vij*dwi; } }
    double dt=1e-6; for(int i=0;i<n;i++){ v[i]+=dt*a[i]; e[i]+=dt*de[i]; x[i]+=dt*v[i]; }
  }
  double t=now()-t0; double chk=0; for(int i=0;i<n;i++) chk+=e[i]+v[i];
  printf("n=%d h/dx=%.1f steps=%d pairs/step=%ld  %.2f ns per pair (both passes)  chk=%.6f\n",n,hr,steps,pairs/steps,1e9*t/pairs,chk);
  return 0; }
