// Fixture for the format test: deliberately not in the project style.
int  twice( int x ){return 2*x;}
