# core of perception (see components/perception/README.md)
