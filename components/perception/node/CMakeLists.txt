# node of perception
